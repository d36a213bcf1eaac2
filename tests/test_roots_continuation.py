"""The argument-principle count, the spectral count it confirms, and the Newton-continued locus.

Each is checked against a method it does not use: the exact crossing analysis
(eq. 24, :func:`quarter_car_stability`), the argument principle of
``tests/_independent.py`` (imaginary axis only, no bound), collocation with its
own convergence check (:func:`characteristic_roots`), and scipy's Hungarian
assignment. The guards are shown to fire: a count that disagrees, a set that
misses a root.
"""

from __future__ import annotations

import numpy as np
import pytest

from delaysusp.analysis import roots as R
from delaysusp.analysis.locus import _assignment, root_locus
from delaysusp.analysis.quasipoly import QuasiPolynomial, quasi_polynomial_from_dde
from delaysusp.analysis.stability import quarter_car_stability
from delaysusp.model.quarter_car import PAPER_TABLE2, quarter_car_dde
from tests._independent import rhp_zero_count

# (c_r [N*s/m], tau [s]) across stable and unstable cells of the paper's chart (Fig. 8 range)
CELLS = [(800.0, 0.4), (1300.0, 0.024), (1300.0, 0.027), (1300.0, 0.12), (1300.0, 0.2)]
CELLS += [(1960.0, 1.1875), (2560.0, 0.8275), (520.0, 1.0575), (2920.0, 0.95), (1540.0, 0.35)]


def _dde(cr):
    return quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(cr))


@pytest.mark.parametrize("cr,tau", CELLS)
def test_winding_count_equals_the_crossing_analysis(cr, tau):
    car = PAPER_TABLE2.with_adjustable_damping(cr)
    exact = quarter_car_stability(car, 1.01 * tau).unstable_roots_at(tau)  # eq. 24 switches
    qp = quasi_polynomial_from_dde(quarter_car_dde(car))
    assert R.rhp_winding_count(qp, tau) == exact
    z = rhp_zero_count(qp.p, qp.q, tau)  # the other argument principle: axis only, no bound
    assert abs(z - exact) < 0.05


@pytest.mark.parametrize("cr,tau", [(1300.0, 0.116), (2500.0, 0.09)])
def test_count_right_of_a_line_equals_collocation(cr, tau):
    """``D(s + c)``: roots right of ``Re s = c``, including a real one (``H(0) < 0`` there)."""
    dde = _dde(cr)
    qp = quasi_polynomial_from_dde(dde)
    r = R.characteristic_roots(dde, tau, count=7)  # converged collocation, Newton-polished
    assert r.converged
    re = np.sort(r.roots.real)[::-1]
    for c in 0.5 * (re[:-1] + re[1:]):  # lines between consecutive real parts
        if np.min(np.abs(r.roots.real - c)) < 1e-3:
            continue
        expected = int(r.multiplicity[r.roots.real > c].sum())
        assert R.rhp_winding_count(R._shifted(qp, float(c), tau), tau) == expected


def test_winding_count_refuses_roots_on_the_axis():
    # P(s) = s^2 + 1: poles of H = D/P on the axis
    assert R.rhp_winding_count(QuasiPolynomial([1.0, 0.0, 1.0], [0.5]), 0.1) is None
    # D(0) = 0: a root of D at s = 0
    assert R.rhp_winding_count(QuasiPolynomial([1.0, 3.0, 1.0], [-1.0]), 0.1) is None


@pytest.mark.parametrize("cr,tau", CELLS[:5] + [pytest.param(*CELLS[5], marks=pytest.mark.slow)])
def test_verified_count_equals_the_checked_collocation(cr, tau):
    dde = _dde(cr)
    fast = R._verified_unstable_count(dde, tau, R.MAX_NODES)
    checked = R._unstable_roots(dde, tau, R.MAX_NODES)  # N and a finer N agree
    assert checked.converged
    assert fast == checked.unstable_count


def test_a_disagreeing_winding_count_falls_back_to_the_checked_path(monkeypatch):
    dde = _dde(1300.0)
    truth = R.count_unstable_roots(dde, 0.12)
    monkeypatch.setattr(R, "rhp_winding_count", lambda qp, tau: truth + 2)
    assert R._verified_unstable_count(dde, 0.12, R.MAX_NODES) is None
    assert R.count_unstable_roots(dde, 0.12) == truth  # the finer-eigensolve path answered
    assert R.spectral_unstable_count(dde, 0.12) == truth


def test_newton_continuation_refuses_a_set_that_misses_a_root():
    dde = _dde(1300.0)
    qp = quasi_polynomial_from_dde(dde)
    top = R.characteristic_roots(dde, 0.15, count=5).roots
    # from the true four rightmost: the same roots at the next delay as from scratch
    r = R.newton_continued_roots(dde, 0.152, top[:4], 4, qp=qp)
    ref = R.characteristic_roots(dde, 0.152, count=4)
    assert r is not None
    np.testing.assert_allclose(np.sort_complex(r.roots), np.sort_complex(ref.roots), rtol=1e-10)
    # without the second: Newton alone is blind to it, the argument principle is not
    missing = np.delete(top, 1)
    assert R.newton_continued_roots(dde, 0.152, missing, 4, qp=qp) is None
    blind = R.newton_continued_roots(dde, 0.152, missing, 4)  # no qp: no count
    assert blind is not None and not np.allclose(
        np.sort_complex(blind.roots), np.sort_complex(ref.roots)
    )


def test_locus_equals_roots_from_scratch_at_every_delay():
    dde = _dde(1300.0)
    taus = np.linspace(0.0, 0.3, 21)
    locus = root_locus(dde, taus, count=4)
    assert np.all(locus.converged)
    for k in range(1, taus.size, 3):  # every third delay from scratch (each costs 4.4 eigensolves)
        ref = R.characteristic_roots(dde, float(taus[k]), count=4)
        np.testing.assert_allclose(
            locus.spectral_abscissa[k], ref.spectral_abscissa, rtol=1e-9, atol=1e-9
        )
        got = locus.roots[k][np.isfinite(locus.roots[k])]  # tau = 0: two pairs only
        np.testing.assert_allclose(
            np.sort_complex(got), np.sort_complex(ref.roots), rtol=1e-9, atol=1e-9
        )
    # the crossing delays of eq. 24 (0.02567, 0.05171, 0.09155, ... s) bracket the sign changes
    car = PAPER_TABLE2.with_adjustable_damping(1300.0)
    switches = [s.tau for s in quarter_car_stability(car, 0.3).switches]
    for z in locus.sign_changes():
        assert min(abs(z - s) for s in switches) < 0.01


def test_assignment_is_the_hungarian_optimum():
    linear_sum_assignment = pytest.importorskip("scipy.optimize").linear_sum_assignment
    rng = np.random.default_rng(3)
    for n in (1, 2, 4, 6, 7):
        for _ in range(20):
            cost = rng.random((n, n))
            cols = _assignment(cost)
            ref = linear_sum_assignment(cost)[1]
            assert cost[np.arange(n), cols].sum() == pytest.approx(
                cost[np.arange(n), ref].sum(), rel=1e-12
            )
