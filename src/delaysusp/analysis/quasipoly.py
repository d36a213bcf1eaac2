"""Characteristic quasi-polynomial ``D(s, tau) = P(s) + Q(s) exp(-s tau)``.

Eq. (4), (15)-(17) of Wang, Luo & Zhang (2023). Coefficients are stored in
ascending powers of ``s`` (the :mod:`numpy.polynomial` convention).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly

from ..model.dde import LinearDDE
from ..model.quarter_car import QuarterCar

__all__ = [
    "QuasiPolynomial",
    "quasi_polynomial_from_dde",
    "quarter_car_quasi_polynomial",
    "quarter_car_coefficients",
    "even_part_in_u",
]


def _trim(c) -> np.ndarray:
    """Float copy without trailing (highest-power) exact zeros; ``[0.]`` if all zero."""
    c = np.atleast_1d(np.array(c, dtype=float))
    nonzero = np.flatnonzero(c)
    return c[: nonzero[-1] + 1].copy() if nonzero.size else np.zeros(1)


@dataclass(frozen=True, eq=False)
class QuasiPolynomial:
    """``D(s, tau) = P(s) + Q(s) exp(-s tau)`` with real polynomials ``P``, ``Q``.

    Parameters
    ----------
    p, q : array_like
        Coefficients of ``P`` and ``Q`` in ascending powers of ``s``
        (``p[k]`` multiplies ``s**k``); units follow the model (the quarter
        car's closed form is in [kg^2 s^-4 ...], the DDE form is monic).
    """

    p: np.ndarray
    q: np.ndarray

    def __post_init__(self) -> None:
        p, q = _trim(self.p), _trim(self.q)
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q))):
            raise ValueError("quasi-polynomial coefficients must be finite")
        if not np.any(p):
            raise ValueError("P(s) must not be identically zero")
        p.setflags(write=False)
        q.setflags(write=False)
        object.__setattr__(self, "p", p)
        object.__setattr__(self, "q", q)

    def __repr__(self) -> str:
        def coeffs(c: np.ndarray) -> str:
            return "[" + ", ".join(f"{v:.6g}" for v in c) + "]"

        return f"QuasiPolynomial(p={coeffs(self.p)}, q={coeffs(self.q)})"

    @property
    def degree(self) -> int:
        """Degree of ``P`` (the number of characteristic roots at tau = 0 for retarded D)."""
        return len(self.p) - 1

    @property
    def is_retarded(self) -> bool:
        """True when ``deg Q < deg P`` (retarded: finitely many roots in any right half plane)."""
        return not np.any(self.q) or len(self.q) < len(self.p)

    @property
    def has_delay_term(self) -> bool:
        """False when ``Q`` vanishes (the delay has no effect)."""
        return bool(np.any(self.q))

    def P(self, s):
        """``P(s)`` at complex ``s`` [1/s]."""
        return npoly.polyval(s, self.p)

    def Q(self, s):
        """``Q(s)`` at complex ``s`` [1/s]."""
        return npoly.polyval(s, self.q)

    def dP(self, s):
        """``P'(s)``."""
        return npoly.polyval(s, npoly.polyder(self.p)) if len(self.p) > 1 else 0.0 * s

    def dQ(self, s):
        """``Q'(s)``."""
        return npoly.polyval(s, npoly.polyder(self.q)) if len(self.q) > 1 else 0.0 * s

    def __call__(self, s, tau: float):
        """``D(s, tau)`` at complex ``s`` [1/s] and delay ``tau`` [s]."""
        s = np.asarray(s, dtype=complex)
        return self.P(s) + self.Q(s) * np.exp(-s * tau)

    def derivative_s(self, s, tau: float):
        """``dD/ds`` at ``(s, tau)``."""
        s = np.asarray(s, dtype=complex)
        return self.dP(s) + (self.dQ(s) - tau * self.Q(s)) * np.exp(-s * tau)

    def at_zero_delay(self) -> np.ndarray:
        """Coefficients of ``D(s, 0) = P(s) + Q(s)`` (eq. 5), ascending."""
        return _trim(npoly.polyadd(self.p, self.q))

    def crossing_polynomial(self) -> np.ndarray:
        """``F`` of eq. (21) as a polynomial in ``u = omega**2`` (ascending).

        ``F(omega) = |P(i omega)|^2 - |Q(i omega)|^2``; since ``|P(i w)|^2 =
        P(s) P(-s)`` on ``s = i w`` it is even in ``omega``.
        """
        return npoly.polysub(even_part_in_u(self.p, self.p), even_part_in_u(self.q, self.q))

    def scaled(self, factor: float) -> QuasiPolynomial:
        """Both polynomials multiplied by ``factor`` (same roots)."""
        return QuasiPolynomial(self.p * factor, self.q * factor)

    def to_dict(self) -> dict[str, list[float]]:
        """Coefficients, ascending powers of s."""
        return {"p": self.p.tolist(), "q": self.q.tolist()}


def even_part_in_u(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``A(i w) conj(B(i w))`` real part as a polynomial in ``u = w**2``.

    For real polynomials ``A``, ``B``, ``Re[A(i w) B(-i w)]`` is the even part
    of ``A(s) B(-s)`` evaluated at ``s**2 = -u``.
    """
    b_minus = np.asarray(b, dtype=float) * (-1.0) ** np.arange(len(b))
    prod = npoly.polymul(a, b_minus)
    even = prod[0::2]
    return even * (-1.0) ** np.arange(len(even))


def _interpolate(value_at, order: int, radius: float) -> np.ndarray:
    """Coefficients of the degree-``order`` polynomial ``s -> value_at(s)``.

    Interpolation at ``order + 1`` points on a circle of ``radius`` (a
    discrete Fourier transform), which keeps coefficients of very different
    magnitudes accurate when ``radius`` is the polynomial's root scale. The
    circle is rotated off the real axis, where real eigenvalues of ``A`` may lie.
    """
    npts = order + 1
    base = radius * np.exp(0.3j)  # rotation: no node on the real axis
    nodes = base * np.exp(2j * np.pi * np.arange(npts) / npts)
    values = np.array([value_at(s) for s in nodes])
    coeffs = np.fft.fft(values) / npts  # c_k base**k
    return (coeffs / base ** np.arange(npts)).real


def quasi_polynomial_from_dde(dde: LinearDDE) -> QuasiPolynomial:
    """``det(sI - A - B exp(-s tau)) = P(s) + Q(s) exp(-s tau)``, derived from ``A``, ``B``.

    For a delayed matrix of rank one the determinant is affine in
    ``z = exp(-s tau)`` (matrix determinant lemma), so ``P(s) = det(sI - A)``
    and ``Q(s) = det(sI - A - B) - det(sI - A) = -det(sI - A) v^T (sI - A)^-1 u``
    for ``B = u v^T``. Both are interpolated at points on a circle. ``P`` is monic.

    Raises
    ------
    ValueError
        If ``rank(B) > 1``: the determinant then has ``exp(-k s tau)`` terms
        for ``k > 1`` that this single-term form cannot hold.
    """
    rank = dde.delayed_rank()
    if rank > 1:
        raise ValueError(
            f"delayed matrix B has rank {rank}; only rank <= 1 (one delayed force) "
            "gives the form P(s) + Q(s) exp(-s tau)"
        )
    n = dde.order
    identity = np.eye(n)
    eig = np.abs(np.linalg.eigvals(dde.A))
    eig = eig[eig > 0]
    radius = float(np.exp(np.mean(np.log(eig)))) if eig.size else 1.0
    p = _interpolate(lambda s: np.linalg.det(s * identity - dde.A), n, radius)
    p[-1] = 1.0  # det(sI - A) is monic; drop the round-off in the leading coefficient
    powers = radius ** np.arange(n + 1)
    # Coefficients that vanish exactly (e.g. odd powers when there is no damping) come
    # back as round-off: zero those far below the largest balanced term.
    p[np.abs(p) * powers < 1e-13 * np.max(np.abs(p) * powers)] = 0.0
    if rank == 0:
        return QuasiPolynomial(p, np.zeros(1))
    # B = u v^T; det(M - u v^T) = det(M) (1 - v^T M^-1 u) with M = sI - A, so
    # Q(s) = -det(M) v^T M^-1 u: evaluated directly, without the cancellation of
    # det(M - B) - det(M), so a tiny delayed gain keeps its relative accuracy.
    left, sigma, right = np.linalg.svd(dde.B)
    u, v = left[:, 0] * sigma[0], right[0]

    def q_at(s: complex) -> complex:
        m = s * identity - dde.A
        return -np.linalg.det(m) * (v @ np.linalg.solve(m, u))

    q = _interpolate(q_at, n, radius)
    q[-1] = 0.0  # deg Q < n for a retarded system
    powers = radius ** np.arange(n + 1)
    q[np.abs(q) * powers < 1e-13 * np.max(np.abs(q) * powers)] = 0.0
    return QuasiPolynomial(p, q)


def quarter_car_coefficients(
    *,
    sprung_mass,
    unsprung_mass,
    suspension_stiffness,
    tire_stiffness,
    base_damping,
    adjustable_damping,
) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients of ``P`` and ``Q``, eq. (16)-(17) of Wang et al. (2023), for arrays of cars.

    The one closed form of the quarter car's quasi-polynomial: the scalar
    :func:`quarter_car_quasi_polynomial` and the batched stability charts
    (:mod:`delaysusp.analysis.chart`) both use it.

    Parameters
    ----------
    sprung_mass, unsprung_mass, suspension_stiffness, tire_stiffness, base_damping, adjustable_damping : float or array_like
        The :class:`~delaysusp.model.quarter_car.QuarterCar` fields [SI]
        (``m2``, ``m1``, ``k2``, ``k1``, ``c2``, ``c_r``), broadcast together.

    Returns
    -------
    p, q : ndarray, shape (..., 5)
        Ascending coefficients (``p[..., k]`` multiplies ``s**k``), not monic;
        ``q[..., 4] = 0`` (``deg Q = 3``), so both stack alike.
    """
    m1, m2, k1, k2, c2, cr = np.broadcast_arrays(
        *(
            np.asarray(v, dtype=float)
            for v in (
                unsprung_mass,
                sprung_mass,
                tire_stiffness,
                suspension_stiffness,
                base_damping,
                adjustable_damping,
            )
        )
    )
    stiffness_term = m2 * k1 + m2 * k2 + m1 * k2
    zero = np.zeros_like(m1)
    p = np.stack([k1 * k2, k1 * c2, stiffness_term, (m1 + m2) * c2, m1 * m2], axis=-1)  # eq. (16)
    q = np.stack([zero, k1 * cr, zero, (m1 + m2) * cr, zero], axis=-1)  # eq. (17)
    return p, q


def quarter_car_quasi_polynomial(car: QuarterCar) -> QuasiPolynomial:
    """Closed form of eq. (16)-(17) of Wang et al. (2023).

    ``P(s) = m1 m2 s^4 + (m1 + m2) c2 s^3 + (m2 k1 + m2 k2 + m1 k2) s^2 + k1 c2 s + k1 k2``
    and ``Q(s) = c_r ((m1 + m2) s^3 + k1 s)``, in [kg^2/s^4] scale (not monic);
    computed by :func:`quarter_car_coefficients`.
    """
    return QuasiPolynomial(*quarter_car_coefficients(**car.to_dict()))
