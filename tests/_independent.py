"""Independent reference methods used only by the tests.

The argument principle counts zeros of ``D(s, tau) = P(s) + Q(s) exp(-s tau)``
in the open right half plane from the winding of ``D(i w)`` along the
imaginary axis, with no use of the crossing analysis under test.
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial import polynomial as npoly


def rhp_zero_count(p, q, tau: float) -> float:
    """Number of zeros of a retarded quasi-polynomial with ``Re s > 0``.

    ``H(s) = D(s) / (s + rho)^n`` (n = deg P, rho > 0) has the same zeros in
    the right half plane as ``D`` and no poles there; it tends to the leading
    coefficient of ``P`` on the large semicircle. The argument principle on
    the contour down the imaginary axis gives ``Z = -(1/pi) * darg_{w: 0 -> inf} H(i w)``.
    Returns a float that must be close to an integer (the caller checks).
    """
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    n = len(p) - 1
    scale = max(np.max(np.abs(np.roots(p[::-1]))), 1.0)
    if len(q) > 1 and np.any(q[1:]):
        qq = np.trim_zeros(q, "b")
        if len(qq) > 1:
            scale = max(scale, np.max(np.abs(np.roots(qq[::-1]))))
    rho = scale

    def H(w):
        s = 1j * w
        return (npoly.polyval(s, p) + npoly.polyval(s, q) * np.exp(-s * tau)) / (s + rho) ** n

    # Resolve exp(-i w tau) where the delayed term is not small, then a log tail.
    w_dense = 50.0 * scale
    step = 0.05 / max(tau, 1e-9)
    dense = np.linspace(0.0, w_dense, int(min(w_dense / step, 2e6)) + 2000)
    tail = np.geomspace(w_dense, 1e6 * scale, 4000)
    w = np.unique(np.concatenate([dense, tail]))
    for _ in range(40):
        h = H(w)
        inc = np.angle(h[1:] / h[:-1])
        bad = np.abs(inc) > 0.2
        if not bad.any():
            break
        mids = 0.5 * (w[:-1][bad] + w[1:][bad])
        w = np.sort(np.concatenate([w, mids]))
    else:
        raise RuntimeError("argument principle did not resolve the phase")
    total = np.sum(inc)
    # Remaining phase from w_max to infinity: H -> p_n; correct for the finite end.
    total += np.angle(p[-1] / h[-1])
    return -total / np.pi


def quasi_polynomial_value(A, B, s, tau):
    """``det(sI - A - B exp(-s tau))`` directly from the matrices."""
    n = A.shape[0]
    return np.linalg.det(s * np.eye(n) - A - B * np.exp(-s * tau))
