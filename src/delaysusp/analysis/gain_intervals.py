"""Damping gains that are stable for every delay, and at zero delay (section 3.2 of the paper).

For ``P(s) + g Q1(s) exp(-s tau)`` with ``P`` independent of the gain ``g``:
the gains stable at ``tau = 0`` come from the Routh-Hurwitz boundaries of
``P + g Q1``; stability for *every* delay additionally needs
``|g| < g* = sqrt(inf_w |P(iw)|^2 / |Q1(iw)|^2)`` (no crossing frequency),
from the stationary points of that ratio. Endpoints are exact roots, not a scan.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly

from .quasipoly import even_part_in_u
from .realroots import real_roots
from .routh import routh_table

__all__ = ["GainInterval", "zero_delay_stable_gains", "delay_independent_gain_intervals"]


@dataclass(frozen=True)
class GainInterval:
    """An interval of a gain (e.g. ``c_r`` [N*s/m]); ``hi`` may be ``inf``."""

    lo: float
    hi: float
    lo_closed: bool = True
    hi_closed: bool = False

    def __contains__(self, g: float) -> bool:
        above = g >= self.lo if self.lo_closed else g > self.lo
        below = g <= self.hi if self.hi_closed else g < self.hi
        return above and below

    def __str__(self) -> str:
        hi = "inf" if math.isinf(self.hi) else f"{self.hi:.6g}"
        return (
            f"{'[' if self.lo_closed else '('}{self.lo:.6g}, {hi}{']' if self.hi_closed else ')'}"
        )

    def to_list(self) -> list[float | None]:
        return [self.lo, None if math.isinf(self.hi) else self.hi]

    def to_dict(self) -> dict:
        return {
            "lo": self.lo,
            "hi": None if math.isinf(self.hi) else self.hi,
            "lo_closed": self.lo_closed,
            "hi_closed": self.hi_closed,
        }


def _odd_part_in_u(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``Im[A(i w) conj(B(i w))] / w`` as a polynomial in ``u = w^2``."""
    b_minus = np.asarray(b, dtype=float) * (-1.0) ** np.arange(len(b))
    prod = npoly.polymul(a, b_minus)
    odd = prod[1::2]
    return odd * (-1.0) ** np.arange(len(odd)) if odd.size else np.zeros(1)


def zero_delay_stable_gains(p, q_unit) -> list[GainInterval]:
    """Gains ``g >= 0`` for which ``P(s) + g Q1(s)`` is Hurwitz (tau = 0), exact boundaries.

    A boundary is a gain where a root sits on the imaginary axis: ``s = 0``
    (``P(0) + g Q1(0) = 0``) or ``s = i w`` with ``Im[P(iw) conj Q1(iw)] = 0``
    and ``g = -Re[P(iw) / Q1(iw)]``; or where the degree drops.
    """
    p = np.asarray(p, dtype=float)
    q = np.asarray(q_unit, dtype=float)
    boundaries: set[float] = set()
    if q[0] != 0.0:
        g = -p[0] / q[0]
        if g > 0:
            boundaries.add(float(g))
    for r in real_roots(_odd_part_in_u(p, q), 0.0):
        s = 1j * math.sqrt(r.x)
        qv = complex(npoly.polyval(s, q))
        if abs(qv) <= 1e-9 * float(npoly.polyval(abs(s), np.abs(q))):
            continue  # Q1(i w) = 0 (e.g. skyhook at the wheel-hop zero): no gain puts a root there
        g = -(complex(npoly.polyval(s, p)) / qv).real
        if g > 0:
            boundaries.add(float(g))
    if len(q) == len(p) and q[-1] != 0:
        g = -p[-1] / q[-1]
        if g > 0:
            boundaries.add(float(g))
    edges = sorted(boundaries)

    def stable(g: float) -> bool:
        return routh_table(npoly.polyadd(p, g * q)).stable

    points = [0.0, *edges]
    intervals: list[GainInterval] = []
    for i, lo in enumerate(points):
        hi = points[i + 1] if i + 1 < len(points) else math.inf
        mid = 0.5 * (lo + hi) if math.isfinite(hi) else 2.0 * lo + 1.0
        if stable(mid):
            lo_closed = stable(lo) if i == 0 else False
            if intervals and intervals[-1].hi == lo and stable(lo):
                intervals[-1] = GainInterval(intervals[-1].lo, hi, intervals[-1].lo_closed, False)
            else:
                intervals.append(GainInterval(lo, hi, lo_closed, False))
    return intervals


def _axis_ratio(p: np.ndarray, q: np.ndarray, u: float) -> float:
    """``|P(iw)|^2 / |Q1(iw)|^2`` at ``u = w^2``, evaluated on the axis (fewer cancellations)."""
    s = 1j * math.sqrt(u)
    pv = abs(npoly.polyval(s, p))
    if pv <= 1e-12 * npoly.polyval(abs(s), np.abs(p)):
        return 0.0  # P(i w) = 0 up to round-off: an undamped mode (no instantaneous damping)
    qv = abs(npoly.polyval(s, q))
    return float(pv**2 / qv**2) if qv > 0 else math.inf


def delay_independent_gain_intervals(p, q_unit) -> list[GainInterval]:
    """Gains ``g >= 0`` with ``P + g Q1 exp(-s tau)`` stable for every ``tau >= 0``.

    Conditions a and b of the paper (eq. 8-14): stable at tau = 0 and
    ``F_g(u) = A(u) - g^2 B(u)`` without a positive root, where ``A = |P|^2``,
    ``B = |Q1|^2`` on the imaginary axis. A root exists iff ``g^2 >= A/B`` at
    some ``u > 0``, so the bound is ``g* = sqrt(inf A/B)``, found exactly from
    the stationary points ``A'B - AB' = 0``.
    """
    p = np.asarray(p, dtype=float)
    q = np.asarray(q_unit, dtype=float)
    zero_delay = zero_delay_stable_gains(p, q)
    A = even_part_in_u(p, p)
    B = even_part_in_u(q, q)
    if not np.any(B):
        return zero_delay
    candidates: list[tuple[float, bool]] = []  # (value of A/B, attained at u > 0)
    for r in real_roots(B, 0.0):
        if abs(npoly.polyval(r.x, A)) <= 1e-12 * npoly.polyval(r.x, np.abs(A)):
            candidates.append((0.0, True))  # P and Q1 vanish together on the axis
    stationary = npoly.polysub(
        npoly.polymul(npoly.polyder(A), B), npoly.polymul(A, npoly.polyder(B))
    )
    for r in real_roots(stationary, 0.0):
        if npoly.polyval(r.x, B) > 0:
            candidates.append((_axis_ratio(p, q, r.x), True))
    if B[0] > 0:
        candidates.append((float(A[0] / B[0]), False))
    if len(A) == len(B):
        candidates.append((float(A[-1] / B[-1]), False))
    if not candidates:
        return zero_delay
    ratio, attained = min(candidates, key=lambda c: (c[0], not c[1]))
    bound = math.sqrt(max(ratio, 0.0))
    out = []
    for iv in zero_delay:
        lo, hi = iv.lo, min(iv.hi, bound)
        hi_closed = (not attained) if hi == bound and bound < iv.hi else iv.hi_closed
        if hi > lo or (hi == lo and iv.lo_closed and hi_closed):
            out.append(GainInterval(lo, hi, iv.lo_closed, hi_closed))
    return out
