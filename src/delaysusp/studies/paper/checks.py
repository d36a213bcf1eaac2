"""Independent checks of the exact stability analysis by the spectral method.

The crossing analysis (:func:`~delaysusp.analysis.stability.quarter_car_stability`)
finds the delays where roots cross the imaginary axis from ``F(omega) = 0``
and eq. (24). Chebyshev collocation of the delay equation
(:mod:`delaysusp.analysis.roots`) knows nothing of ``F``, ``theta`` or eq. (24):
each check below counts or locates roots with it and puts the result beside
the analytic one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...analysis.roots import characteristic_roots, count_unstable_roots
from ...analysis.stability import StabilityAnalysis
from ...model.quarter_car import QuarterCar, quarter_car_dde

__all__ = [
    "SegmentCheck",
    "CrossingCheck",
    "CriticalCheck",
    "segment_checks",
    "crossing_checks",
    "critical_check",
]


@dataclass(frozen=True)
class SegmentCheck:
    """Root count between two stability switches, analytic vs spectral (independent).

    Attributes
    ----------
    lo, hi : float
        Segment of delays [s] between consecutive switches.
    tau : float
        Midpoint where both counts are taken [s].
    analytic, spectral : int
        Roots with ``Re s > 0`` from the crossing analysis and from Chebyshev
        collocation of the DDE (:func:`~delaysusp.analysis.roots.count_unstable_roots`).
    """

    lo: float
    hi: float
    tau: float
    analytic: int
    spectral: int

    @property
    def agree(self) -> bool:
        return self.analytic == self.spectral

    def to_dict(self) -> dict:
        return {
            "lo_s": self.lo,
            "hi_s": self.hi,
            "tau_s": self.tau,
            "analytic": self.analytic,
            "spectral": self.spectral,
            "agree": self.agree,
        }


@dataclass(frozen=True)
class CrossingCheck:
    """Spectral root nearest ``i omega_i`` at the first crossing delay ``tau_{i,0}``.

    Attributes
    ----------
    omega : float
        Crossing frequency from ``F(omega) = 0`` [rad/s].
    tau : float
        ``tau_{i,0}`` [s].
    root : complex
        Nearest characteristic root from the spectral method [1/s]; ``Re`` ~ 0
        and ``Im`` ~ ``omega`` confirm the crossing independently.
    """

    omega: float
    tau: float
    root: complex

    def to_dict(self) -> dict:
        return {
            "omega": self.omega,
            "tau_s": self.tau,
            "root_re": self.root.real,
            "root_im": self.root.imag,
        }


@dataclass(frozen=True)
class CriticalCheck:
    """Spectral root counts just before and after the critical delay.

    Attributes
    ----------
    tau : float
        Critical delay ``tau*`` from the crossing analysis [s].
    before, after : int
        Roots with ``Re s > 0`` at ``tau* - offset`` and ``tau* + offset``.
    offset : float
        [s].
    """

    tau: float
    before: int
    after: int
    offset: float

    def to_dict(self) -> dict:
        return {
            "tau_s": self.tau,
            "spectral_unstable_roots_before": self.before,
            "spectral_unstable_roots_after": self.after,
            "offset_s": self.offset,
        }


def segment_checks(car: QuarterCar, a: StabilityAnalysis, upto: float) -> list[SegmentCheck]:
    """Re-count every segment between switches of ``a`` up to ``upto`` [s] spectrally."""
    edges = [0.0] + [sw.tau for sw in a.switches if sw.tau <= upto]
    edges = sorted(set(edges)) + [min(upto, a.tau_max)]
    dde = quarter_car_dde(car)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        if hi <= lo:
            continue
        mid = 0.5 * (lo + hi)
        out.append(
            SegmentCheck(lo, hi, mid, a.unstable_roots_at(mid), count_unstable_roots(dde, mid))
        )
    return out


def crossing_checks(car: QuarterCar, a: StabilityAnalysis) -> list[CrossingCheck]:
    """The spectral root nearest each crossing ``i omega_i`` at its first delay."""
    dde = quarter_car_dde(car)
    out = []
    for c in a.crossings:
        if not c.delays:
            continue
        r = characteristic_roots(dde, c.delays[0], count=8)
        nearest = r.roots[np.argmin(np.abs(r.roots - 1j * c.omega))]
        out.append(CrossingCheck(c.omega, c.delays[0], complex(nearest)))
    return out


def critical_check(car: QuarterCar, tau: float, offset: float = 1e-4) -> CriticalCheck:
    """Count unstable roots spectrally at ``tau -/+ offset`` [s] around a critical delay."""
    dde = quarter_car_dde(car)
    return CriticalCheck(
        tau,
        count_unstable_roots(dde, tau - offset),
        count_unstable_roots(dde, tau + offset),
        offset,
    )
