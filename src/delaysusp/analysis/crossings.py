"""One imaginary-axis crossing of a quasi-polynomial's roots, and one stability switch.

A crossing frequency ``omega`` with phase ``theta`` (eq. 21-23 of the paper)
puts a root pair on the imaginary axis at every delay
``tau_k = (theta + 2 pi k) / omega`` (eq. 24), in the direction of eq. 30.
:mod:`delaysusp.analysis.stability` builds these and counts with them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Crossing", "StabilitySwitch", "TWO_PI", "switch_delay"]

TWO_PI = 2.0 * math.pi


def switch_delay(theta: float, omega: float, k: int) -> float:
    """``tau_{i,k} = (theta + 2 k pi) / omega`` [s], eq. (24): the one formula for every use."""
    return (theta + TWO_PI * k) / omega


def _delays_up_to(theta: float, omega: float, tau: float) -> int:
    """``#{k >= 0 : tau_{i,k} <= tau}``, exactly as :func:`switch_delay` computes ``tau_{i,k}``.

    The floor formula ``floor((tau omega - theta) / 2 pi) + 1`` gives the count up
    to rounding, then the listed delays decide the last one either way. A delay
    range far beyond ``2**52`` periods is counted in exact rational arithmetic
    (the product ``tau omega`` may overflow a float).
    """
    if not tau >= switch_delay(theta, omega, 0):
        return 0
    x = (tau * omega - theta) / TWO_PI
    if not (math.isfinite(x) and x < 2.0**52):
        # so many periods that no float delay is listed here: exact rationals, no rounding
        from fractions import Fraction  # 4 ms of imports (decimal), only for this case

        exact = (Fraction(tau) * Fraction(omega) - Fraction(theta)) / Fraction(TWO_PI)
        return math.floor(exact) + 1
    k = max(int(math.floor(x)), 0)
    while switch_delay(theta, omega, k + 1) <= tau:
        k += 1
    while k > 0 and switch_delay(theta, omega, k) > tau:
        k -= 1
    return k + 1


@dataclass(frozen=True)
class Crossing:
    """A pair of characteristic roots ``+-i omega`` on the imaginary axis.

    Attributes
    ----------
    omega : float
        Crossing frequency [rad/s], a positive root of ``F`` (eq. 21).
    theta : float
        ``omega * tau`` modulo ``2 pi`` at the crossing [rad], in [0, 2 pi) (eq. 23).
    cos_theta, sin_theta : float
        From eq. (23), ``exp(-i theta) = -P(i omega) / Q(i omega)``.
    direction : int
        ``sgn Re ds/dtau = sgn F'(omega)`` (eq. 30): +1 the pair moves into the
        right half plane as tau grows, -1 it returns, 0 for a repeated root of
        ``F`` (the pair touches the axis without crossing).
    delays : list of float
        ``tau_{i,k} = (theta + 2 k pi) / omega <= tau_max`` [s] (eq. 24).
        Only the first ones when the analysis cut the list
        (:attr:`StabilityAnalysis.delays_truncated`); :attr:`delay_count` counts all.
    repeated : bool
        ``omega`` is a repeated root of ``F`` (degenerate).
    q_vanishes : bool
        ``Q(i omega) = P(i omega) = 0``: ``i omega`` is a root for every delay (degenerate).
    total_delays : int or None
        Number of delays ``<= tau_max`` when more than are listed (``None``: all listed).
    """

    omega: float
    theta: float
    cos_theta: float
    sin_theta: float
    direction: int
    delays: list[float]
    repeated: bool = False
    q_vanishes: bool = False
    total_delays: int | None = None

    @property
    def delay_count(self) -> int:
        """Number of critical delays ``tau_{i,k} <= tau_max``, listed or not."""
        return len(self.delays) if self.total_delays is None else self.total_delays

    @property
    def first_delay(self) -> float:
        """``tau_{i,0} = theta / omega`` [s] (eq. 24), whether or not it is <= ``tau_max``."""
        return switch_delay(self.theta, self.omega, 0)

    def delays_up_to(self, tau: float) -> int:
        """``#{k : tau_{i,k} <= tau}`` for any delay ``tau`` [s], closed form (eq. 24)."""
        if self.q_vanishes:
            return 0
        return _delays_up_to(self.theta, self.omega, tau)

    @property
    def frequency_hz(self) -> float:
        """Crossing frequency [Hz]."""
        return self.omega / TWO_PI

    @property
    def period_of_delays(self) -> float:
        """Spacing ``2 pi / omega`` of successive critical delays [s] (eq. 34)."""
        return TWO_PI / self.omega

    def __repr__(self) -> str:
        head = f"Crossing(omega={self.omega:.6g} rad/s ({self.frequency_hz:.4g} Hz)"
        if self.q_vanishes:
            return f"{head}, Q(i omega) = 0: a root for every delay)"
        kind = {1: "destabilising", -1: "stabilising"}.get(self.direction, "touching")
        n = self.delay_count
        if n == 0:
            delays = "no delay in range"
        elif n == 1:
            delays = f"delay {self.delays[0]:.6g} s"
        else:
            delays = f"{n} delays {self.delays[0]:.6g} s + k*{self.period_of_delays:.6g} s"
        return f"{head}, theta={self.theta:.5g} rad, {kind}, {delays})"

    def to_dict(self) -> dict:
        out = {
            "omega": self.omega,
            "frequency_hz": self.frequency_hz,
            "theta": self.theta,
            "cos_theta": self.cos_theta,
            "sin_theta": self.sin_theta,
            "direction": self.direction,
            "delays": list(self.delays),
            "repeated": self.repeated,
            "q_vanishes": self.q_vanishes,
        }
        if self.total_delays is not None:  # only when cut: the recorded outputs keep their keys
            out["delays_truncated"] = True
            out["delays_total"] = self.total_delays
        return out


@dataclass(frozen=True)
class StabilitySwitch:
    """Roots crossing the imaginary axis at delay ``tau`` [s].

    ``unstable_roots_after`` counts right-half-plane roots just after ``tau``.
    """

    tau: float
    omega: float
    direction: int
    unstable_roots_after: int

    def to_dict(self) -> dict:
        return {
            "tau": self.tau,
            "omega": self.omega,
            "direction": self.direction,
            "unstable_roots_after": self.unstable_roots_after,
        }
