"""Chebyshev collocation of the delay equation's generator, and Newton polishing of its roots.

The spectral method of :mod:`delaysusp.analysis.roots`: the infinitesimal
generator of ``x' = A x + B x(t - tau)`` on ``[-tau, 0]`` discretised at
Chebyshev extremal nodes (Breda, Maset & Vermiglio) gives a matrix whose
rightmost eigenvalues approximate the characteristic roots; Newton on
``det(sI - A - B exp(-s tau))`` then polishes each to machine precision, with a
backward-error residual as the certificate.
"""

from __future__ import annotations

import numpy as np

from ..model.dde import LinearDDE

__all__ = ["chebyshev_nodes", "collocation_matrix", "newton_refine", "backward_error"]

#: Newton iterations at most per root.
_NEWTON_MAXITER = 30


# ---------------------------------------------------------------------------
# discretization
# ---------------------------------------------------------------------------


def chebyshev_nodes(nodes: int, tau: float) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev extremal nodes on [-tau, 0] and the differentiation matrix.

    Parameters
    ----------
    nodes : int
        ``N >= 1``; there are ``N + 1`` nodes.
    tau : float
        Delay [s], > 0.

    Returns
    -------
    theta : ndarray, shape (N + 1,)
        ``theta_j = tau (cos(j pi / N) - 1) / 2`` [s], from 0 down to -tau.
    D : ndarray, shape (N + 1, N + 1)
        ``d/dtheta`` of the interpolating polynomial at the nodes [1/s]
        (Trefethen, *Spectral Methods in MATLAB*, 2000, program ``cheb``).
    """
    N = int(nodes)
    if N < 1:
        raise ValueError(f"nodes must be >= 1, got {nodes!r}")
    j = np.arange(N + 1)
    x = np.cos(np.pi * j / N)
    c = np.where((j == 0) | (j == N), 2.0, 1.0) * (-1.0) ** j
    dx = x[:, None] - x[None, :]
    D = np.outer(c, 1.0 / c) / (dx + np.eye(N + 1))
    D -= np.diag(D.sum(axis=1))  # negative-sum trick, Trefethen eq. (6.6)
    theta = tau * (x - 1.0) / 2.0
    return theta, D * (2.0 / tau)


def collocation_matrix(dde: LinearDDE, tau: float, nodes: int) -> np.ndarray:
    """Pseudospectral approximation of the infinitesimal generator [1]_.

    Parameters
    ----------
    dde : LinearDDE
        System ``x' = A x + B x(t - tau)``.
    tau : float
        Delay [s], > 0.
    nodes : int
        Discretization size ``N``.

    Returns
    -------
    ndarray, shape (n (N + 1), n (N + 1))
        Block row 0: ``[A, 0, ..., 0, B]`` (``theta_0 = 0``, ``theta_N = -tau``);
        block rows ``j >= 1``: ``D[j] kron I_n``.
    """
    n = dde.order
    _, D = chebyshev_nodes(nodes, tau)
    size = n * (nodes + 1)
    G = np.empty((size, size))
    G[n:, :] = np.kron(D[1:], np.eye(n))
    G[:n, :] = 0.0
    G[:n, :n] = dde.A
    G[:n, -n:] += dde.B
    return G


# ---------------------------------------------------------------------------
# characteristic matrix, Newton, residual
# ---------------------------------------------------------------------------


def _char_matrices(dde: LinearDDE, s: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray]:
    """``M(s)`` and ``M'(s)`` for a vector of ``s``, shape (k, n, n)."""
    n = dde.order
    z = np.exp(-s * tau)[:, None, None]
    eye = np.eye(n)
    M = s[:, None, None] * eye - dde.A - dde.B * z
    dM = eye + tau * dde.B * z
    return M, dM


def backward_error(dde: LinearDDE, s, tau: float) -> np.ndarray:
    """Normwise backward error of ``s`` as a root of ``det M(s) = 0`` [3]_ [-].

    ``sigma_min(M(s)) / (|s| + ||A||_2 + ||B||_2 |exp(-s tau)|)``: the
    smallest relative perturbation of ``(I, A, B)`` that makes ``s`` an exact
    root; near machine precision for a converged root.
    """
    s = np.atleast_1d(np.asarray(s, dtype=complex))
    M, _ = _char_matrices(dde, s, tau)
    smin = np.linalg.svd(M, compute_uv=False)[:, -1]
    scale = (
        np.abs(s) + np.linalg.norm(dde.A, 2) + np.linalg.norm(dde.B, 2) * np.abs(np.exp(-s * tau))
    )
    return smin / np.where(scale > 0, scale, 1.0)


def _trace_or_inf(m: np.ndarray, dm: np.ndarray) -> complex:
    """``tr(m^-1 dm)``; ``inf`` for an exactly singular ``m``: its ``s`` is a root already.

    (A least-squares "solution" there has a small trace, and ``1 / tr`` would
    throw that start onto another root.)
    """
    try:
        return complex(np.trace(np.linalg.solve(m, dm)))
    except np.linalg.LinAlgError:
        return complex(np.inf)


def newton_refine(
    dde: LinearDDE, s0, tau: float, *, maxiter: int = _NEWTON_MAXITER
) -> tuple[np.ndarray, np.ndarray]:
    """Newton's method on ``det M(s) = 0`` from each start in ``s0``.

    Step ``s <- s - 1 / tr(M^{-1} M')`` (Jacobi's formula). Real starts stay
    real (the step of a real matrix at real ``s`` is real).

    Returns
    -------
    s : ndarray of complex
        Refined roots [1/s].
    converged : ndarray of bool
        The last step was below ``8 eps |s|``.
    """
    s = np.atleast_1d(np.array(s0, dtype=complex))
    real = s.imag == 0.0
    done = np.zeros(s.shape, dtype=bool)
    for _ in range(maxiter):
        active = ~done
        if not np.any(active):
            break
        sa = s[active]
        M, dM = _char_matrices(dde, sa, tau)
        try:
            tr = np.trace(np.linalg.solve(M, dM), axis1=1, axis2=2)
        except np.linalg.LinAlgError:
            tr = np.array([_trace_or_inf(m, d) for m, d in zip(M, dM, strict=True)])
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(np.abs(tr) > 0, 1.0 / tr, 0.0)
        step = np.where(np.isfinite(step), step, 0.0)
        step = np.where(real[active], step.real, step)
        s[active] = sa - step
        small = np.abs(step) <= 8 * np.finfo(float).eps * np.maximum(np.abs(sa), 1.0)
        idx = np.flatnonzero(active)
        done[idx[small]] = True
    return s, done
