"""Performance indices of section 4 of [1]_ from sampled signals.

Body acceleration ``z2''`` [m/s^2] (including the delayed damper force),
suspension travel ``z2 - z1`` [m], dynamic tire load ``k1 (z1 - q)`` [N]:
RMS ``sqrt((1/T) int_0^T y^2 dt)``, peak ``max |y|``, and the road-holding ratio
of dynamic to static tire load. The integrator computes the same integrals on
the fly (Simpson per step); these functions serve sampled series (CSV, other
simulators) and the tests.

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
"""

from __future__ import annotations

import numpy as np

__all__ = ["rms", "peak", "tire_load_ratio", "envelope_growth_rate"]


def rms(t, y) -> float:
    """RMS over the window ``sqrt((1/T) int y^2 dt)`` by the trapezoidal rule [units of y].

    Parameters
    ----------
    t : array_like
        Sample times [s], increasing, at least two.
    y : array_like
        Samples.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.size < 2 or t.shape != y.shape:
        raise ValueError("need at least two samples of t and y of the same shape")
    span = t[-1] - t[0]
    if span <= 0:
        raise ValueError("t must increase")
    return float(np.sqrt(np.trapezoid(y * y, t) / span))


def peak(y) -> float:
    """Peak magnitude ``max |y|``."""
    y = np.asarray(y, dtype=float)
    return float(np.max(np.abs(y))) if y.size else 0.0


def tire_load_ratio(dynamic_load, static_load: float) -> float:
    """Road holding: dynamic tire load [N] (RMS or peak) over the static ``(m1 + m2) g`` [N]."""
    if static_load <= 0:
        raise ValueError("static load must be > 0")
    return float(dynamic_load) / float(static_load)


def envelope_growth_rate(t, y, t_from: float = 0.0) -> float:
    """Exponential growth rate [1/s] of the envelope of an oscillation.

    Least-squares slope of ``log |y|`` at the local maxima of ``|y|`` after
    ``t_from``, each refined by a parabola through the three samples around
    it. Positive: growing; negative: decaying. Meaningful when one mode
    dominates the window (e.g. the wheel-hop pair near the critical delay).

    Raises
    ------
    ValueError
        Fewer than three maxima in the window.
    """
    t = np.asarray(t, dtype=float)
    a = np.abs(np.asarray(y, dtype=float))
    sel = t >= t_from
    t, a = t[sel], a[sel]
    i = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1
    if i.size < 3:
        raise ValueError("fewer than three maxima: window too short")
    y0, y1, y2 = a[i - 1], a[i], a[i + 1]
    denom = y0 - 2 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.where(denom != 0, 0.5 * (y0 - y2) / denom, 0.0)
    amp = y1 - 0.25 * (y0 - y2) * d
    tm = t[i] + d * (t[i + 1] - t[i])
    good = amp > 0
    slope = np.polyfit(tm[good], np.log(amp[good]), 1)[0]
    return float(slope)
