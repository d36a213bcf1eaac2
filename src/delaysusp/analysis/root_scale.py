"""How far right, and how fine: the scale of the characteristic roots that matter.

The spectral method of :mod:`~delaysusp.analysis.roots` needs two numbers
before it discretises: a radius that bounds every root with ``Re s >= 0``
(:func:`rhp_radius`, from the norms of the system's matrices) and the number
of Chebyshev nodes that resolves the roots up to that scale for a delay
(:func:`required_nodes`; about ``0.6 scale tau + 12``, checked empirically
against a finer discretization in the tests). :func:`resolvable` and
:func:`max_resolved_delay` say in advance whether a delay is within the
:data:`MAX_NODES` budget, so that a command refuses an unresolvable request
before it computes.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.dde import LinearDDE
from .quasipoly import QuasiPolynomial

__all__ = [
    "dde_from_quasi_polynomial",
    "cauchy_radius",
    "rhp_radius",
    "effective_delays",
    "initial_nodes",
    "root_scale",
    "required_nodes",
    "resolvable",
    "max_resolved_delay",
    "MAX_NODES",
]

#: Largest discretization size tried before giving up (matrix of size n (N + 1)).
MAX_NODES = 320


def dde_from_quasi_polynomial(qp: QuasiPolynomial) -> LinearDDE:
    """Companion-form DDE whose ``det(sI - A - B e^{-s tau})`` is ``D(s, tau) / p_n``.

    ``x`` = (y, y', ..., y^{(n-1)}) for ``P(d/dt) y + Q(d/dt) y(t - tau) = 0``.
    Only retarded quasi-polynomials (``deg Q < deg P``).
    """
    if not qp.is_retarded:
        raise ValueError("only retarded quasi-polynomials (deg Q < deg P) are supported")
    n = qp.degree
    if n < 1:
        raise ValueError("P must have degree >= 1")
    lead = qp.p[-1]
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1, :] = -qp.p[:-1] / lead
    B = np.zeros((n, n))
    B[-1, : len(qp.q)] = -qp.q / lead
    return LinearDDE(
        A=A, B=B, E=np.zeros((n, 1)), description="companion form of a quasi-polynomial"
    )


def cauchy_radius(qp) -> float:
    """Radius [1/s] beyond which ``|Q(s)| < |P(s)|`` for the quasi-polynomial ``qp``.

    The positive root of ``|p_n| r^n - sum_{k<n} (|p_k| + |q_k|) r^k`` (a
    Cauchy-type bound): no root of ``P + Q e^{-s tau}`` with ``Re s >= 0`` lies
    beyond it, for any delay.
    """
    p = np.abs(qp.p)
    q = np.zeros_like(p)
    q[: len(qp.q)] = np.abs(qp.q)
    c = -(p + q)
    c[-1] = p[-1]
    roots = np.roots(c[::-1])
    real = roots[np.abs(roots.imag) <= 1e-9 * np.maximum(np.abs(roots), 1.0)].real
    return float(max(real.max(initial=0.0), 0.0)) * (1.0 + 1e-9)


def rhp_radius(dde: LinearDDE) -> float:
    """Radius [1/s] of a disc holding every characteristic root with ``Re s >= 0``, any tau.

    With ``|exp(-s tau)| <= 1`` for ``Re s >= 0``: for ``rank B <= 1`` the
    roots of ``P + Q e^{-s tau}`` there satisfy ``|P(s)| <= |Q(s)|``, hence lie
    within the Cauchy-type bound of ``|s|^n - sum (|p_k| + |q_k|) |s|^k``;
    otherwise ``|s| <= ||A||_2 + sum_k ||B_k||_2`` (balanced coordinates; one
    term per delay name, so the bound holds for any delays).
    """
    if dde.is_single_delay and dde.delayed_rank() <= 1:
        from .quasipoly import quasi_polynomial_from_dde

        return cauchy_radius(quasi_polynomial_from_dde(dde))
    import scipy.linalg  # only for systems of delayed rank > 1: keeps `roots` free of scipy

    Ab, T = scipy.linalg.matrix_balance(dde.A + dde.B, permute=False)
    Tinv = np.diag(1.0 / np.diag(T))
    mats = (dde.B,) if dde.is_single_delay else dde.delay_matrices
    return float(
        np.linalg.norm(Tinv @ dde.A @ T, 2) + sum(np.linalg.norm(Tinv @ Bk @ T, 2) for Bk in mats)
    )


def _has_delayed_term(dde: LinearDDE) -> bool:
    return any(np.any(Bk) for Bk in ((dde.B,) if dde.is_single_delay else dde.delay_matrices))


def effective_delays(dde: LinearDDE, tau) -> tuple[float | np.ndarray, float]:
    """The delay(s) handed to the collocation and the largest one that matters [s].

    A single-delay system keeps a float (its arithmetic unchanged). A delay
    whose matrix is zero is set to 0 so that it does not stretch the interval.
    """
    if np.ndim(tau) == 0 and not isinstance(tau, dict):
        if not (isinstance(tau, (int, float, np.integer, np.floating)) and math.isfinite(tau)):
            raise ValueError(f"tau must be a finite number >= 0 [s], got {tau!r}")
        if tau < 0:
            raise ValueError(f"tau must be a finite number >= 0 [s], got {tau!r}")
    taus = dde.delays_vector(tau)
    if dde.is_single_delay:
        t = float(taus[0]) if np.any(dde.B) else 0.0
        return t, t
    taus = np.where([np.any(Bk) for Bk in dde.delay_matrices], taus, 0.0)
    return taus, float(taus.max())


def _nodes_for(scale: float, tau: float) -> float:
    # e^{lambda theta} on [-tau, 0] has Chebyshev bandwidth |lambda| tau / 2; about
    # 12 more modes reach round-off (Trefethen, Approximation Theory, ch. 8).
    need = 0.6 * scale * tau
    return max(10.0, math.ceil(need) + 12.0) if math.isfinite(need) else math.inf


def initial_nodes(scale: float, tau: float, max_nodes: int = MAX_NODES) -> int:
    return int(min(max_nodes, _nodes_for(scale, tau)))


def root_scale(dde: LinearDDE, tau: float, re_min: float | None) -> float:
    """Modulus [1/s] of the wanted roots that sets the discretization size."""
    scale = max(
        float(np.max(np.abs(np.linalg.eigvals(dde.A + dde.B)), initial=0.0)),
        float(np.max(np.abs(np.linalg.eigvals(dde.A)), initial=0.0)),
        1.0 / tau,
    )
    if re_min is not None:
        # roots with Re s >= re_min lie where |P| <= |Q| e^{-re_min tau}; use the
        # RHP disc as the scale (the wanted set is checked anyway)
        scale = max(scale, rhp_radius(dde))
    return scale


def required_nodes(
    system: LinearDDE | QuasiPolynomial, tau, *, re_min: float | None = None
) -> float:
    """Chebyshev nodes ``N`` :func:`characteristic_roots` starts from at delay(s) ``tau`` [s].

    ``0.6 |s| tau_max + 12`` for the scale ``|s|`` of the wanted roots (the
    rightmost ones; with ``re_min``, every root in the disc of
    :func:`rhp_radius`). Computed from ``A`` and ``B`` alone, before any
    matrix of size ``n (N + 1)`` is built; 0 when no discretization is needed
    (``tau = 0`` or no delayed term). A float: it may exceed any array size.
    """
    dde = system if isinstance(system, LinearDDE) else dde_from_quasi_polynomial(system)
    _, tau_eff = effective_delays(dde, tau)
    if tau_eff == 0.0:
        return 0.0
    return _nodes_for(root_scale(dde, tau_eff, re_min), tau_eff)


#: The starting size may be at most this share of ``max_nodes``: the finer
#: discretization that checks it must be clearly finer (here by >= 18 %).
_CHECK_SHARE = 0.85


def resolvable(
    system: LinearDDE | QuasiPolynomial,
    tau,
    *,
    re_min: float | None = None,
    max_nodes: int = MAX_NODES,
) -> bool:
    """:func:`characteristic_roots` can resolve the roots at ``tau`` within ``max_nodes``.

    The starting size (:func:`required_nodes`) leaves room for a clearly finer
    discretization to check it. Nothing is discretised to decide this.
    """
    return required_nodes(system, tau, re_min=re_min) <= _CHECK_SHARE * max_nodes


def max_resolved_delay(
    system: LinearDDE | QuasiPolynomial,
    *,
    re_min: float | None = None,
    max_nodes: int = MAX_NODES,
) -> float:
    """Largest delay [s] that is :func:`resolvable` (``inf`` without a delayed term).

    With several delays: the largest of them (it sets the discretization).
    """
    dde = system if isinstance(system, LinearDDE) else dde_from_quasi_polynomial(system)
    if not _has_delayed_term(dde):
        return math.inf
    # 0.6 scale tau + 12 <= share * max_nodes, the scale taken at tau >= 1 / scale
    # (the 1 / tau term of the scale only matters far below this bound)
    scale = max(root_scale(dde, math.inf, re_min), 1e-300)
    budget = _CHECK_SHARE * max_nodes - 13.0  # the ceil of 0.6 scale tau may add 1
    return max(budget, 0.0) / (0.6 * scale)
