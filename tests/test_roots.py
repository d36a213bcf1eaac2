"""Characteristic roots: closed forms, exact crossing analysis, qpmr, convergence in N."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.special import lambertw

from delaysusp import PAPER_TABLE2, LinearDDE, quarter_car_dde
from delaysusp.analysis.collocation import backward_error, collocation_matrix
from delaysusp.analysis.locus import MAX_LOCUS_WORK, locus_work, root_locus
from delaysusp.analysis.quasipoly import quarter_car_quasi_polynomial
from delaysusp.analysis.roots import (
    characteristic_roots,
    count_unstable_roots,
    max_resolved_delay,
    resolvable,
    rhp_radius,
    spectral_unstable_count,
)
from delaysusp.analysis.stability import quarter_car_stability

from ._strategies import quarter_cars

CAR_1300 = PAPER_TABLE2.with_adjustable_damping(1300.0)


def scalar_dde(a: float) -> LinearDDE:
    """x' = -a x(t - tau)."""
    return LinearDDE(A=[[0.0]], B=[[-a]], E=[[0.0]])


def lambert_roots(a: float, tau: float, count: int) -> np.ndarray:
    """s = W_k(-a tau) / tau (Hale & Verduyn Lunel, 1993), Im >= 0, rightmost first."""
    s = np.array([lambertw(-a * tau, k) / tau for k in range(-count - 3, count + 4)])
    s = s[s.imag >= -1e-12]
    return s[np.argsort(-s.real)][:count]


@pytest.mark.parametrize(("a", "tau"), [(1.0, 0.5), (2.0, 1.0), (0.5, 3.0), (10.0, 0.2)])
def test_scalar_equation_matches_lambert_w(a, tau):
    ref = lambert_roots(a, tau, 6)
    res = characteristic_roots(scalar_dde(a), tau, 6)
    assert res.converged
    assert_allclose(res.roots, ref, rtol=1e-12, atol=1e-12)
    assert np.all(res.residuals < 1e-14)


@pytest.mark.parametrize("a", [0.3, 1.0, 7.0])
def test_scalar_equation_critical_delay(a):
    tc = math.pi / (2 * a)  # x' = -a x(t - tau) is stable iff a tau < pi / 2
    at = characteristic_roots(scalar_dde(a), tc, 1)
    assert_allclose(at.roots[0], 1j * a, atol=1e-12 * a)
    assert characteristic_roots(scalar_dde(a), tc * 0.99, 1).spectral_abscissa < 0
    assert characteristic_roots(scalar_dde(a), tc * 1.01, 1).spectral_abscissa > 0
    assert count_unstable_roots(scalar_dde(a), tc * 1.01) == 2


def _eig_error(dde, tau, nodes, ref):
    ev = np.linalg.eigvals(collocation_matrix(dde, tau, nodes))
    return np.array([np.min(np.abs(ev - r)) for r in ref])


def test_convergence_in_number_of_nodes_lambert():
    a, tau = 2.0, 1.0
    ref = lambert_roots(a, tau, 3)
    errs = [float(np.max(_eig_error(scalar_dde(a), tau, n, ref))) for n in (4, 8, 12, 16, 24)]
    assert all(e2 < e1 for e1, e2 in zip(errs[:3], errs[1:4], strict=True)), errs
    assert errs[0] > 1e-4  # too few nodes is visibly wrong: the check can fail
    assert errs[-1] < 1e-10


def test_convergence_in_number_of_nodes_quarter_car():
    tau = 0.3
    # reference: companion form of the closed-form quasi-polynomial (eq. 16-17), not the
    # DDE matrices, polished by Newton
    ref = characteristic_roots(quarter_car_quasi_polynomial(CAR_1300), tau, 3).roots
    dde = quarter_car_dde(CAR_1300)
    errs = [float(np.max(_eig_error(dde, tau, n, ref) / np.abs(ref))) for n in (8, 14, 20, 40)]
    assert errs[0] > 1e-3 > errs[2] > errs[3]
    assert errs[3] < 1e-9


def test_paper_case_unstable_pair_at_026():
    res = characteristic_roots(quarter_car_dde(CAR_1300), 0.026, 4)
    top = res.roots[0]
    assert top.real > 0 and abs(top.imag - 95.0) < 1.0
    assert res.unstable_count == 2
    assert np.all(res.residuals < 1e-14)
    # independent: the closed-form quasi-polynomial (eq. 16-17) vanishes there
    qp = quarter_car_quasi_polynomial(CAR_1300)
    scale = abs(qp.P(top)) + abs(qp.Q(top) * np.exp(-top * 0.026))
    assert abs(qp(top, 0.026)) < 1e-13 * scale
    stable = characteristic_roots(quarter_car_dde(CAR_1300), 0.024, 4)
    assert stable.spectral_abscissa < 0


def test_quasi_polynomial_and_dde_inputs_agree():
    a = characteristic_roots(quarter_car_dde(CAR_1300), 0.1, 5).roots
    b = characteristic_roots(quarter_car_quasi_polynomial(CAR_1300), 0.1, 5).roots
    assert_allclose(a, b, rtol=1e-10)


def test_zero_delay_is_eigenvalues_of_a_plus_b():
    dde = quarter_car_dde(CAR_1300)
    res = characteristic_roots(dde, 0.0, 4)
    ev = np.linalg.eigvals(dde.A + dde.B)
    for r in res.roots:
        assert np.min(np.abs(ev - r)) < 1e-10 * abs(r)


def test_result_sorted_upper_half_and_dict():
    res = characteristic_roots(quarter_car_dde(CAR_1300), 0.2, 6)
    assert np.all(res.roots.imag >= 0)
    assert np.all(np.diff(res.roots.real) <= 0)
    d = res.to_dict()
    assert list(d)[:3] == ["tau", "roots", "spectral_abscissa"]
    assert d["roots"][0] == {"re": res.roots[0].real, "im": res.roots[0].imag}
    assert len(d["residuals"]) == len(d["damping_ratio"]) == len(d["roots"]) == 6


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"tau": -1.0}, "tau"),
        ({"tau": math.nan}, "tau"),
        ({"tau": 0.1, "count": 0}, "count"),
        ({"tau": 0.1, "count": None}, "count, re_min"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        characteristic_roots(quarter_car_dde(CAR_1300), **kwargs)


def test_backward_error_detects_non_root():
    dde = quarter_car_dde(CAR_1300)
    root = characteristic_roots(dde, 0.026, 1).roots[0]
    assert backward_error(dde, root, 0.026)[0] < 1e-15
    assert backward_error(dde, root + 0.5, 0.026)[0] > 1e-6


def test_rhp_radius_bounds_unstable_roots():
    dde = quarter_car_dde(CAR_1300)
    R = rhp_radius(dde)
    for tau in (0.03, 0.3, 1.0):
        res = characteristic_roots(dde, tau, count=1, re_min=0.0)
        assert np.all(np.abs(res.roots[res.roots.real > 0]) <= R)


# --- spectral method vs the exact crossing analysis (stability.py) -------------------

cars = quarter_cars()


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(car=cars, tau=st.floats(0.001, 0.4))
def test_spectral_count_matches_crossing_analysis(car, tau):
    analysis = quarter_car_stability(car, 0.5)
    near = [sw.tau for sw in analysis.switches if abs(sw.tau - tau) < 1e-4]
    if near:  # on a crossing the count is decided by round-off; skip that sliver
        return
    expected = analysis.unstable_roots_at(tau)
    got = count_unstable_roots(quarter_car_dde(car), tau)
    assert got == expected
    abscissa = characteristic_roots(quarter_car_dde(car), tau, 1).spectral_abscissa
    assert (abscissa < 0) == analysis.is_stable_at(tau)


def test_locus_agrees_with_analytic_crossings():
    car = CAR_1300
    analysis = quarter_car_stability(car, 0.3)
    taus = np.linspace(0.0, 0.3, 121)
    locus = root_locus(quarter_car_dde(car), taus, 3)
    for t, a in zip(taus, locus.spectral_abscissa, strict=True):
        if min(abs(t - sw.tau) for sw in analysis.switches) > 1e-4:
            assert (a < 0) == analysis.is_stable_at(float(t)), t
    # every delay where stability changes is found, within the grid step
    changes = locus.sign_changes()
    edges = [b for a, b in analysis.stable_delay_intervals if b < 0.3]
    edges += [a for a, b in analysis.stable_delay_intervals if a > 0]
    assert len(changes) == len(edges)
    for e in edges:
        assert np.min(np.abs(changes - e)) < 0.3 / 120
    # at each analytic crossing delay a root sits on the imaginary axis at i omega
    for sw in analysis.switches:
        res = characteristic_roots(quarter_car_dde(car), sw.tau, count=1, re_min=-1e-3)
        assert np.min(np.abs(res.roots - 1j * sw.omega)) < 1e-8 * sw.omega
    assert np.all(locus.max_residual < 1e-13)


# --- independent root finder: qpmr (QPmR, Vyhlidal & Zitek 2009) ------------------------


@pytest.mark.filterwarnings("ignore::numpy.exceptions.ComplexWarning")  # inside qpmr
@pytest.mark.parametrize(
    ("cr", "tau"), [(1300.0, 0.024), (1300.0, 0.026), (1300.0, 0.1), (800, 0.4)]
)
def test_roots_match_qpmr(cr, tau):
    qpmr = pytest.importorskip(
        "qpmr", reason="qpmr (QPmR port, test-only dependency: pip install qpmr) not installed"
    )
    car = PAPER_TABLE2.with_adjustable_damping(cr)
    qp = quarter_car_quasi_polynomial(car)
    coefs = np.zeros((2, len(qp.p)))
    coefs[0] = qp.p
    coefs[1, : len(qp.q)] = qp.q
    re_cut = -1.5 / tau  # finitely many roots to the right of it (retarded chains)
    ours = characteristic_roots(quarter_car_dde(car), tau, count=None, re_min=re_cut).roots
    im_max = 400.0
    assert ours.size >= 2 and np.all(ours.imag < im_max - 20)
    ref, _ = qpmr.qpmr(coefs, np.array([0.0, tau]), region=(re_cut - 5, 5.0, -1.0, im_max))
    ref = ref[(ref.imag >= -1e-6) & (ref.real >= re_cut)]
    ref = np.where(np.abs(ref.imag) < 1e-6, ref.real, ref)
    assert ref.size == ours.size
    for r in ref:
        assert np.min(np.abs(ours - r)) < 1e-6 * abs(r)
    for r in ours:
        assert np.min(np.abs(ref - r)) < 1e-6 * abs(r)


# --- issue 11: long delays -----------------------------------------------------------------


@pytest.mark.parametrize("tau", [0.3, 1.0, 5.0])
def test_roots_at_long_delays_agree_with_the_exact_count(tau):
    """The rightmost roots at long delays: every one the exact count puts in the right
    half plane is there (6 asked for; at 5 s there are 38), or the method says it cannot."""
    dde = quarter_car_dde(CAR_1300)
    exact = quarter_car_stability(CAR_1300, tau).unstable_roots_at(tau)
    res = characteristic_roots(dde, tau, 6)
    assert res.converged and res.consistent_with(exact)
    assert res.unstable_count == min(exact, 2 * 6) or res.roots[-1].real > 0
    assert not res.consistent_with(exact + 2) or res.roots[-1].real > 0
    # all roots in the right half plane: counted, or refused (no count it cannot stand behind)
    count = spectral_unstable_count(dde, tau)
    assert count == exact or (count is None and not resolvable(dde, tau, re_min=-1.0))
    if tau <= 1.0:
        assert count == exact


def test_the_spectral_count_can_contradict_and_is_caught():
    """Before: at tau = 100 s, 320 nodes gave a spectral abscissa of -0.005 ('asymptotically
    stable') where the exact analysis counts 738 unstable roots. The check sees it."""
    dde = quarter_car_dde(CAR_1300)
    exact = quarter_car_stability(CAR_1300, 100.0).unstable_roots_at(100.0)
    assert exact == 738
    assert not resolvable(dde, 100.0)
    assert max_resolved_delay(dde) == pytest.approx(5.17, abs=0.01)
    with pytest.warns(RuntimeWarning, match="still moving"):
        res = characteristic_roots(dde, 100.0, 6, max_nodes=60)  # cheap stand-in for 320
    assert not res.consistent_with(exact)


def test_newton_keeps_each_start_on_its_own_root():
    """A start whose M(s) becomes exactly singular is a root: it must stay, not be thrown
    onto a neighbour by a least-squares step (tau = 0.06 s lost all six roots that way)."""
    res = characteristic_roots(quarter_car_dde(CAR_1300), 0.06, 6)
    assert res.converged and np.all(res.newton_converged) and res.notes == []
    assert len({round(r.imag, 6) for r in res.roots}) == 6


def test_locus_refuses_beyond_reach_and_too_much_work():
    dde = quarter_car_dde(CAR_1300)
    with pytest.raises(ValueError, match="delays up to 5.17 s can be resolved"):
        root_locus(dde, np.linspace(0, 100, 50))
    with pytest.raises(ValueError, match=r"more than the limit 25: use at most about \d+ delays"):
        root_locus(dde, np.linspace(0, 5, 1000))
    assert locus_work(dde, np.linspace(0, 5, 1000)) > MAX_LOCUS_WORK


def test_locus_flags_points_that_contradict_the_exact_count():
    taus = np.linspace(0.02, 0.03, 3)
    exact = quarter_car_stability(CAR_1300, 0.03).unstable_roots_at_many(taus)
    locus = root_locus(quarter_car_dde(CAR_1300), taus, 2, exact_unstable_roots=exact)
    assert locus.resolved.all() and locus.to_dict()["exact_unstable_roots"] == exact.tolist()
    wrong = root_locus(quarter_car_dde(CAR_1300), taus, 2, exact_unstable_roots=exact + 4)
    assert not wrong.resolved.any() and "not resolved at 3 of 3" in repr(wrong)
