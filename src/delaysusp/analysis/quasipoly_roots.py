"""Roots of one quasi-polynomial without a discretization: Newton, a shift, the argument principle.

For a delayed matrix of rank one the characteristic function is the
quasi-polynomial ``D(s) = P(s) + Q(s) exp(-s tau)`` (eq. 15) of
:mod:`delaysusp.analysis.quasipoly`. Three tools on it serve
:mod:`delaysusp.analysis.roots` (which re-exports :func:`rhp_winding_count`):

* :func:`_newton_quasi_polynomial`: Newton's method from given starts;
* :func:`_shifted`: ``D(s + c)``, whose zeros right of the imaginary axis are
  those of ``D`` right of ``Re s = c`` (a Taylor shift of ``P`` and ``Q``);
* :func:`rhp_winding_count`: the roots with ``Re s > 0`` by the argument
  principle, an independent check of the spectral counts.
"""

from __future__ import annotations

import math

import numpy as np

from .quasipoly import QuasiPolynomial
from .root_scale import cauchy_radius

__all__ = ["rhp_winding_count"]


def _newton_quasi_polynomial(
    qp: QuasiPolynomial, s0: np.ndarray, tau: float, maxiter: int = 30
) -> tuple[np.ndarray, np.ndarray]:
    """Newton's method on ``D(s) = P(s) + Q(s) exp(-s tau)`` (eq. 15) from each start.

    ``D`` equals ``det M(s)`` for a delayed matrix of rank one
    (:func:`~delaysusp.analysis.quasipoly.quasi_polynomial_from_dde`), so the roots
    are those of :func:`~delaysusp.analysis.collocation.newton_refine`, for a few
    polynomial evaluations a step instead of a batch of linear solves. Same stop:
    the last step below ``8 eps max(|s|, 1)``.
    """
    from numpy.polynomial import polynomial as npoly

    def horner(c, x):  # c ascending, as QuasiPolynomial holds them
        y = np.full_like(x, c[-1]) if len(c) else np.zeros_like(x)
        for a in c[-2::-1]:
            y = y * x + a
        return y

    p, q = qp.p, qp.q
    dp, dq = npoly.polyder(p), npoly.polyder(q) if len(q) > 1 else np.zeros(0)
    s = np.array(s0, dtype=complex)
    real = s.imag == 0.0
    done = np.zeros(s.shape, dtype=bool)
    for _ in range(maxiter):
        if done.all():
            break
        z = np.exp(-s * tau)
        qs = horner(q, s)
        d = horner(p, s) + qs * z
        dd = horner(dp, s) + (horner(dq, s) - tau * qs) * z
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(done, 0.0, d / dd)
        step = np.where(np.isfinite(step), step, 0.0)
        step = np.where(real, step.real, step)
        s = s - step
        done |= np.abs(step) <= 8 * np.finfo(float).eps * np.maximum(np.abs(s), 1.0)
    return s, done


def _taylor_shift(c: np.ndarray, a: float) -> np.ndarray:
    """Ascending coefficients of ``s -> c(s + a)`` (repeated synthetic division, Horner)."""
    out = np.array(c, dtype=float)
    n = out.size
    for k in range(n - 1):
        for j in range(n - 2, k - 1, -1):
            out[j] += a * out[j + 1]
    return out


def _shifted(qp: QuasiPolynomial, c: float, tau: float) -> QuasiPolynomial:
    """``D(s + c) = P(s + c) + Q(s + c) exp(-c tau) exp(-s tau)``: its zeros right of the
    imaginary axis are those of ``D`` right of ``Re s = c``."""
    q = _taylor_shift(qp.q, c) * math.exp(-c * tau) if len(qp.q) else qp.q
    return QuasiPolynomial(_taylor_shift(qp.p, c), q)


#: Largest distance of a winding number from an integer that is still read as that integer.
_WINDING_TOL = 0.05
#: Largest phase step [rad] of ``H(i w)`` between two samples of the winding count.
_PHASE_STEP = 0.3


def rhp_winding_count(qp: QuasiPolynomial, tau: float) -> int | None:
    """Roots of ``D(s) = P(s) + Q(s) exp(-s tau)`` with ``Re s > 0`` by the argument principle.

    ``H(s) = D(s) / P(s) = 1 + Q(s) exp(-s tau) / P(s)`` has the zeros of ``D``
    and the zeros of ``P`` as poles in the right half plane, so
    ``Z_D = Z_P - (1/pi) Delta arg H(i w), w: 0 -> inf`` (the contour down the
    imaginary axis and round the right half plane; ``H(-i w)`` is the conjugate of
    ``H(i w)`` and ``H -> 1`` on the large semicircle: Henrici, *Applied and
    Computational Complex Analysis* I, section 4.10). Beyond the radius
    ``R`` of :func:`rhp_radius`, ``|Q(s)| < |P(s)|`` (its Cauchy-type bound), so
    ``|H - 1| < 1`` there and the phase left from ``R`` to infinity is the
    principal value of ``arg H(i R)``: only ``[0, R]`` is sampled, at most
    :data:`_PHASE_STEP` rad of phase apart (refined where needed). Nothing of the
    collocation is used: an independent count.

    Returns
    -------
    int or None
        The count; ``None`` where it cannot be stood behind: a root of ``D`` or ``P``
        on (or within round-off of) the imaginary axis, a phase not resolved, or a
        winding number not within :data:`_WINDING_TOL` of an integer.
    """
    if not qp.is_retarded or tau <= 0.0:
        return None
    p_roots = np.roots(qp.p[::-1]) if qp.degree else np.zeros(0)
    scale = max(float(np.max(np.abs(p_roots), initial=0.0)), 1.0)
    if np.any(np.abs(p_roots.real) <= 1e-9 * scale):
        return None  # a pole of H on the axis
    z_p = int(np.count_nonzero(p_roots.real > 0))
    w_max = max(cauchy_radius(qp), scale) * (1.0 + 1e-6) + 1.0
    # exp(-i w tau) turns by 0.1 rad per sample; P's roots are resolved by the refinement
    n = int(min(2e5, math.ceil(w_max * tau / 0.1) + 400))
    w = np.linspace(0.0, w_max, n)

    def h_of(w):
        s = 1j * w
        return 1.0 + qp.Q(s) * np.exp(-s * tau) / qp.P(s)

    with np.errstate(divide="ignore", invalid="ignore"):  # a zero of D or P: refused below
        return _winding(h_of, w, z_p)


def _winding(h_of, w: np.ndarray, z_p: int) -> int | None:
    """The count of :func:`rhp_winding_count` from ``H`` sampled on ``w`` (refined)."""
    h = h_of(w)
    if not np.all(np.isfinite(h)):
        return None
    for _ in range(30):
        step = np.angle(h[1:] / h[:-1])
        bad = np.abs(step) > _PHASE_STEP
        if not np.any(bad):
            break
        if w.size > 2e6:
            return None
        mid = 0.5 * (w[:-1][bad] + w[1:][bad])
        w = np.concatenate([w, mid])
        order = np.argsort(w, kind="stable")
        w, h = w[order], np.concatenate([h, h_of(mid)])[order]
        if not np.all(np.isfinite(h)):
            return None
    else:
        return None
    if np.min(np.abs(h)) <= 1e-9 * np.max(np.abs(h)):
        return None  # a root of D on the axis: no winding number
    delta = float(np.sum(step))  # the change of arg H from 0 to i R
    delta -= float(np.angle(h[-1]))  # |H - 1| < 1 beyond R: arg H -> 0 without another turn
    count = z_p - delta / math.pi
    if abs(count - round(count)) > _WINDING_TOL:
        return None
    return int(round(count))
