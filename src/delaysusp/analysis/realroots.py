"""Real roots of real polynomials in an interval, isolated exactly.

Companion-matrix roots (``numpy.roots``) lose real roots that lie close
together: two nearby real roots come back as a complex pair. Here every real
root is isolated between consecutive real roots of the derivative (on each of
those sub-intervals the polynomial is monotone, so it has at most one root
there) and then refined by :func:`scipy.optimize.brentq` to machine precision.
Roots of even multiplicity, where the polynomial touches zero without a sign
change, are found at the derivative's roots and flagged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly
from scipy.optimize import brentq

__all__ = ["RealRoot", "real_roots", "cauchy_bound"]

_TOUCH_RTOL = 1e-12  # |p(x)| at a critical point, relative to sum |c_k x^k|: round-off level


@dataclass(frozen=True)
class RealRoot:
    """A real root ``x`` of a polynomial; ``repeated`` when its multiplicity is > 1."""

    x: float
    repeated: bool = False


def cauchy_bound(coeffs: np.ndarray) -> float:
    """Upper bound on the modulus of every root (ascending coefficients, nonzero leading)."""
    c = np.asarray(coeffs, dtype=float)
    return 1.0 + float(np.max(np.abs(c[:-1] / c[-1]))) if len(c) > 1 else 0.0


def _strip(c: np.ndarray) -> np.ndarray:
    nz = np.flatnonzero(c)
    return c[: nz[-1] + 1] if nz.size else np.zeros(1)


def _magnitude(c: np.ndarray, x: float) -> float:
    """Sum of the absolute terms at ``x``: the scale of round-off in ``p(x)``."""
    return float(npoly.polyval(abs(x), np.abs(c)))


def _isolate(c: np.ndarray, lo: float, hi: float) -> list[RealRoot]:
    """Real roots of ``c`` in the open interval ``(lo, hi)``, ``c`` already scaled."""
    c = _strip(c)
    degree = len(c) - 1
    if degree <= 0:
        return []
    if degree == 1:
        x = -c[0] / c[1]
        return [RealRoot(float(x))] if lo < x < hi else []
    critical = [r.x for r in _isolate(npoly.polyder(c), lo, hi)]
    points = [lo, *critical, hi]
    values = npoly.polyval(np.array(points), c)
    roots: list[RealRoot] = []
    for a, b, fa, fb in zip(points[:-1], points[1:], values[:-1], values[1:], strict=True):
        if fa == 0.0 or fb == 0.0 or np.sign(fa) == np.sign(fb):
            continue
        # Near the root p(x) is round-off noise; stop at a relative bracket of a few ulps.
        x = brentq(
            lambda t: npoly.polyval(t, c),
            a,
            b,
            xtol=4e-16 * max(abs(a), abs(b)),
            rtol=4 * np.finfo(float).eps,
            maxiter=400,
            disp=False,
        )
        roots.append(RealRoot(float(x)))
    # Touching zeros (even multiplicity) and exact zeros at critical points.
    for x, fx in zip(points[1:-1], values[1:-1], strict=True):
        if abs(fx) <= _TOUCH_RTOL * _magnitude(c, x):
            roots.append(RealRoot(float(x), repeated=True))
    roots.sort(key=lambda r: r.x)
    return _merge(roots, c)


def _merge(roots: list[RealRoot], c: np.ndarray) -> list[RealRoot]:
    """Merge roots closer than round-off into one repeated root."""
    merged: list[RealRoot] = []
    for r in roots:
        if merged and abs(r.x - merged[-1].x) <= 1e-7 * max(abs(r.x), abs(merged[-1].x), 1e-300):
            keep = merged[-1] if merged[-1].repeated else r
            merged[-1] = RealRoot(keep.x, repeated=True)
        else:
            merged.append(r)
    return merged


def real_roots(coeffs, lo: float, hi: float | None = None) -> list[RealRoot]:
    """All real roots of a real polynomial in the open interval ``(lo, hi)``.

    Parameters
    ----------
    coeffs : array_like
        Coefficients, ascending powers.
    lo, hi : float
        Interval; ``hi=None`` means the Cauchy root bound.

    Returns
    -------
    list of RealRoot
        Sorted ascending; ``repeated`` marks roots where the polynomial
        touches zero (or two roots closer than 1e-7 relative).
    """
    c = _strip(np.asarray(coeffs, dtype=float))
    if len(c) <= 1:
        return []
    # Balance coefficient magnitudes: x = scale * y.
    nz = np.flatnonzero(c)
    low = nz[0]
    scale = (abs(c[low]) / abs(c[-1])) ** (1.0 / (len(c) - 1 - low)) if len(c) - 1 > low else 1.0
    scaled = c * scale ** np.arange(len(c))
    scaled = scaled / np.max(np.abs(scaled))
    ylo = lo / scale
    yhi = (cauchy_bound(scaled) * 1.01 + 1.0) if hi is None else hi / scale
    return [RealRoot(r.x * scale, r.repeated) for r in _isolate(scaled, ylo, yhi)]
