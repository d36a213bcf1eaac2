"""Exact filtering of a sampled signal by a rational transfer function, mode by mode, in numpy.

A strictly proper ``H(s) = sum_i r_i / (s - p_i)`` with simple poles ``p_i``
[rad/s] and residues ``r_i`` is the parallel sum of first-order modes
``x_i' = p_i x_i + u``, ``y = sum_i r_i x_i``. For an input that is linear
between its samples (first-order hold, what :func:`scipy.signal.lsim` assumes)
each mode advances over one step ``h`` [s] exactly by

    x_i[k+1] = e^(p_i h) x_i[k] + h phi_1(p_i h) u[k] + h phi_2(p_i h) (u[k+1] - u[k])

with ``phi_1(a) = (e^a - 1)/a`` and ``phi_2(a) = (e^a - 1 - a)/a^2`` (the
first-order-hold integrals of Franklin, Powell & Workman, *Digital Control of
Dynamic Systems*, 3rd ed., sec. 6.3.2, for a diagonal ``A``).

The recursion ``x[k+1] = E x[k] + g[k]`` is evaluated by a doubling
(Hillis–Steele) scan: ``log2(N)`` elementwise passes over the record. That keeps :mod:`scipy.signal`
(0.5 s of imports) and a compiled loop (numba: 0.4 s of imports and cache
load) out of a single simulation, where the ISO 2631-1 comfort filter runs
once on a record of a few thousand samples.

Why modes and not the controller canonical state space: poles and residues
computed factor by factor from the weighting's second-order sections are
accurate to rounding, whereas the eigenvectors of an 8th-order companion
matrix are ill-conditioned.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["modal_filter", "phi_functions"]

#: |E^d| below which the scan stops: the remaining terms are at most N * 1e-30 of
#: the largest input term, far below rounding.
_NEGLIGIBLE = 1e-30
# |a| below which phi_1, phi_2 are summed as series: e^a - 1 - a cancels to
# relative error eps/|a| there; 14 terms leave a remainder below 1e-20 at |a| = 0.1.
_SERIES_BELOW = 0.1
_SERIES_TERMS = 14


def phi_functions(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``phi_1(a) = (e^a - 1)/a`` and ``phi_2(a) = (e^a - 1 - a)/a^2`` [-], accurate near 0.

    Parameters
    ----------
    a : ndarray of complex
        ``p h``, a pole [rad/s] times the step [s].
    """
    a = np.asarray(a, dtype=complex)
    small = np.abs(a) < _SERIES_BELOW
    safe = np.where(small, 1.0, a)
    em1 = np.expm1(safe)
    phi1 = em1 / safe
    phi2 = (em1 - safe) / safe**2
    if np.any(small):
        # phi_1 = sum a^k/(k+1)!, phi_2 = sum a^k/(k+2)!, Horner from the top term.
        s1 = np.zeros_like(a)
        s2 = np.zeros_like(a)
        for k in reversed(range(_SERIES_TERMS)):
            s1 = s1 * a + 1.0 / math.factorial(k + 1)
            s2 = s2 * a + 1.0 / math.factorial(k + 2)
        phi1 = np.where(small, s1, phi1)
        phi2 = np.where(small, s2, phi2)
    return phi1, phi2


def modal_filter(poles, residues, u, dt: float) -> np.ndarray:
    """``y`` of ``H(s) = sum_i r_i/(s - p_i)`` driven by ``u`` sampled every ``dt``, from rest.

    Exact for an input linear between samples (the assumption of
    :func:`scipy.signal.lsim`), to rounding.

    Parameters
    ----------
    poles, residues : array_like of complex
        Simple poles ``p_i`` [rad/s] and their residues ``r_i`` [unit of y / (unit
        of u * s)]; complex poles come with their conjugates, so that ``y`` is real.
    u : array_like of float
        Input samples, 1-D [any unit].
    dt : float
        Sampling step [s], > 0.

    Returns
    -------
    ndarray of float
        Output samples, the same length as ``u``; ``y[0] = 0`` (rest).
    """
    p = np.asarray(poles, dtype=complex)
    r = np.asarray(residues, dtype=complex)
    u = np.asarray(u, dtype=float)
    n = u.size
    y = np.zeros(n)
    if n < 2 or p.size == 0:
        return y
    # Conjugate poles give conjugate modes: keep Im p >= 0 and weight the upper ones twice.
    upper = p.imag >= 0.0
    weight = np.where(p[upper].imag > 0.0, 2.0, 1.0)
    p, r = p[upper], r[upper] * weight
    a = p * dt
    phi1, phi2 = phi_functions(a)
    # g[k] drives x[k+1]: the step's integral of the held input (module docstring).
    x = dt * (phi1[:, None] * u[None, :-1] + phi2[:, None] * np.diff(u)[None, :])
    # x[k] <- sum_{i<=k} E^(k-i) g[i] by a doubling scan: after the pass with
    # shift d, x[k] holds the terms i > k - 2d; log2(n) passes, each elementwise.
    power = np.exp(a)  # E^d, squared every pass
    shift = 1
    # Stop once every E^d is negligible: the terms left are below _NEGLIGIBLE times
    # the largest g, and squaring on would only feed subnormals (100x slower).
    while shift < x.shape[1] and np.max(np.abs(power)) > _NEGLIGIBLE:
        x[:, shift:] = x[:, shift:] + power[:, None] * x[:, :-shift]
        power = power * power
        power[np.abs(power) < _NEGLIGIBLE] = 0.0  # per mode: no subnormals
        shift *= 2
    y[1:] = np.real(r @ x)
    return y
