"""The collocation matrix reduced to the delayed row space, against the full one.

* Algebra, exactly: in the basis ``[Q, Q_perp]`` of every past node the full matrix
  (collocation.py) is block triangular, its ``Q`` block is the reduced matrix and its
  ``Q_perp`` block is ``D[1:, 1:] (x) I``; the coupling from ``Q_perp`` back is zero.
* Spectra: the rightmost eigenvalues of both agree to round-off, on the full car
  (rank 4 of 14), the quarter car (rank 1 of 4) and a half car with two delays.
* Roots: ``characteristic_roots`` (which now solves the reduced matrix) equals the
  exact roots found by Newton from the full matrix's eigenvalues.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from delaysusp.analysis.collocation import (
    chebyshev_nodes,
    collocation_matrix,
    delayed_terms,
    newton_refine,
)
from delaysusp.analysis.reduced_collocation import delayed_row_basis, reduced_collocation_matrix
from delaysusp.analysis.roots import characteristic_roots
from delaysusp.model.quarter_car import PAPER_TABLE2, quarter_car_dde
from delaysusp.model.vehicle import preset

CASES = {
    "full-car": (lambda: preset("full-car").dde.with_shared_delay(), 0.02, 13),
    "full-car-long": (lambda: preset("full-car").dde.with_shared_delay(), 0.3, 30),
    "quarter-car": (
        lambda: quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(1300.0)),
        0.03,
        16,
    ),
    "half-car-two-delays": (
        lambda: preset("half-car", delays="per-axle").dde,
        {"tau_front": 0.01, "tau_rear": 0.025},
        18,
    ),
}


def _orthonormal_completion(Q: np.ndarray) -> np.ndarray:
    n, r = Q.shape
    u, _, _ = np.linalg.svd(Q, full_matrices=True)
    return u[:, r:]


@pytest.mark.parametrize("case", list(CASES))
def test_full_matrix_is_block_triangular_with_the_reduced_block(case):
    make, tau, N = CASES[case]
    dde = make()
    n = dde.order
    _, mats = delayed_terms(dde, tau)
    Q = delayed_row_basis(mats)
    r = Q.shape[1]
    assert 0 < r < n
    P = _orthonormal_completion(Q)
    # new coordinates: x_0 as is; at each past node z_j = Q^T x_j, then w_j = P^T x_j
    T = np.zeros((n * (N + 1), n * (N + 1)))
    T[:n, :n] = np.eye(n)
    for j in range(1, N + 1):
        rows = slice(n * j, n * (j + 1))
        T[n + (j - 1) * r : n + j * r, rows] = Q.T
        T[n + N * r + (j - 1) * (n - r) : n + N * r + j * (n - r), rows] = P.T
    G = collocation_matrix(dde, tau, N)
    H = T @ G @ T.T  # T is orthogonal
    k = n + N * r
    scale = np.abs(G).max()
    assert_allclose(H[:k, :k], reduced_collocation_matrix(dde, tau, N), atol=1e-12 * scale)
    assert np.abs(H[:k, k:]).max() <= 1e-12 * scale  # Q_perp history feeds nothing back
    _, D = chebyshev_nodes(N, float(np.max(delayed_terms(dde, tau)[0])))
    assert_allclose(H[k:, k:], np.kron(D[1:, 1:], np.eye(n - r)), atol=1e-12 * scale)


@pytest.mark.parametrize("case", list(CASES))
def test_rightmost_eigenvalues_agree(case):
    make, tau, N = CASES[case]
    dde = make()
    full = np.linalg.eigvals(collocation_matrix(dde, tau, N))
    red = np.linalg.eigvals(reduced_collocation_matrix(dde, tau, N))
    top = red[np.argsort(-red.real)][:12]
    gap = np.abs(top[:, None] - full[None, :]).min(axis=1)
    assert np.all(gap <= 1e-9 * (1.0 + np.abs(top)))


def test_full_rank_delayed_matrix_is_the_full_matrix():
    from delaysusp.model.dde import LinearDDE

    A = np.array([[0.0, 1.0], [-4.0, -0.5]])
    B = np.array([[0.1, 0.0], [0.3, -0.2]])  # rank 2 of 2: nothing to reduce
    dde = LinearDDE(A=A, B=B, E=np.zeros((2, 1)))
    assert np.array_equal(reduced_collocation_matrix(dde, 0.1, 8), collocation_matrix(dde, 0.1, 8))


@pytest.mark.parametrize("case", ["full-car", "full-car-long", "quarter-car"])
def test_characteristic_roots_are_the_full_matrix_roots(case):
    """Roots from the reduced solve against Newton-polished eigenvalues of the full matrix."""
    make, tau, _ = CASES[case]
    dde = make()
    got = characteristic_roots(dde, tau, 4)
    assert got.converged
    full = np.linalg.eigvals(collocation_matrix(dde, tau, got.nodes + 8))
    full = full[full.imag >= 0]
    start = full[np.argsort(-full.real)][:8]
    exact, ok = newton_refine(dde, start, tau)
    exact = exact[ok]
    for s in got.roots:
        assert np.abs(exact - s).min() <= 1e-9 * (1.0 + abs(s))
