"""The collocation matrix of a delay equation whose delayed matrices have low rank, reduced.

The Chebyshev collocation of :func:`~delaysusp.analysis.collocation.collocation_matrix`
keeps all ``n`` components of the history at each of the ``N`` past nodes: a
matrix of size ``n (N + 1)``. The delayed terms ``B_k x(t - tau_k)`` read the
history only through the row space of the ``B_k``: with ``Q`` (``n x r``) an
orthonormal basis of it (``B_k = B_k Q Q^T``), only ``z_j = Q^T x(theta_j)``
is needed at the past nodes, and the matrix has size ``n + r N``:

.. math::

    G_r = \\begin{bmatrix} A + \\sum_k l_0(-\\tau_k) B_k & \\sum_k l_{1:N}(-\\tau_k) \\otimes B_k Q \\\\
          D_{1:N,0} \\otimes Q^T & D_{1:N,1:N} \\otimes I_r \\end{bmatrix}

(``D`` the differentiation matrix, ``l`` the interpolation weights, as in
:func:`~delaysusp.analysis.collocation.collocation_matrix`). In the basis
``[Q, Q_perp]`` the full matrix is block triangular: the ``Q_perp`` components
of the history never enter the delayed terms, so they form a block
``D_{1:N,1:N} (x) I_{n-r}`` that is driven by the rest and drives nothing back.
Hence (exactly, up to rounding)

    ``eig(G) = eig(G_r)`` together with ``n - r`` copies of ``eig(D_{1:N,1:N})``,

the latter being spurious eigenvalues of the pure differentiation with the value
at ``theta = 0`` held (the continuous operator has none). The roots that
approximate characteristic roots are all in ``eig(G_r)``; the dense eigensolve
costs ``((n + r N) / (n (N + 1)))^3`` of the full one (the full car, ``n = 14``,
``r = 4`` dampers: about 1/25 at ``N = 20``). Checked against the full matrix
in ``tests/test_reduced_collocation.py``. The reduction adds no approximation
to the collocation's: it follows from the block structure above.
"""

from __future__ import annotations

import numpy as np

from ..model.dde import LinearDDE
from .collocation import chebyshev_nodes, collocation_matrix, delayed_terms, interpolation_row

__all__ = ["delayed_row_basis", "reduced_collocation_matrix"]


def delayed_row_basis(mats) -> np.ndarray:
    """Orthonormal basis ``Q`` (``n x r``) of the row space of the delayed matrices ``mats``.

    ``r`` is the numerical rank of ``[B_1; B_2; ...]`` (singular values above
    ``max(shape) eps s_max``, numpy's ``matrix_rank`` tolerance).
    """
    stacked = np.vstack([np.asarray(m, dtype=float) for m in mats])
    if not np.any(stacked):
        return np.zeros((stacked.shape[1], 0))
    _, sv, vt = np.linalg.svd(stacked)
    tol = max(stacked.shape) * np.finfo(float).eps * sv[0]
    return vt[: int(np.sum(sv > tol))].T


def reduced_collocation_matrix(dde: LinearDDE, tau, nodes: int) -> np.ndarray:
    """The collocation matrix reduced to the delayed row space (module docstring).

    Parameters
    ----------
    dde : LinearDDE
        System ``x' = A x + sum_k B_k x(t - tau_k)``.
    tau : float or sequence or mapping
        Delay(s) [s] (:func:`~delaysusp.analysis.collocation.delayed_terms`); the
        largest must be > 0.
    nodes : int
        Discretization size ``N`` on ``[-tau_max, 0]``.

    Returns
    -------
    ndarray, shape (n + r N, n + r N)
        With ``r`` the rank of the delayed matrices; the full
        :func:`~delaysusp.analysis.collocation.collocation_matrix` itself when
        ``r = n`` (nothing to reduce).
    """
    n = dde.order
    taus, mats = delayed_terms(dde, tau)
    Q = delayed_row_basis(mats)
    r = Q.shape[1]
    if r == n:
        return collocation_matrix(dde, tau, nodes)
    tau_max = float(taus.max())
    theta, D = chebyshev_nodes(nodes, tau_max)
    N = theta.size - 1
    G = np.zeros((n + r * N, n + r * N))
    G[:n, :n] = dde.A
    for t, Bk in zip(taus, mats, strict=True):
        w = np.zeros(N + 1)
        if t == tau_max:
            w[-1] = 1.0  # the last node is -tau_max exactly
        else:
            w = interpolation_row(theta, -t)
        G[:n, :n] += w[0] * Bk
        G[:n, n:] += np.kron(w[1:][None, :], Bk @ Q)
    G[n:, :n] = np.kron(D[1:, :1], Q.T)
    G[n:, n:] = np.kron(D[1:, 1:], np.eye(r))
    return G
