"""Exact delay-stability analysis vs the paper and vs an independent root count."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from delaysusp.analysis.gain_intervals import (
    delay_independent_gain_intervals,
    zero_delay_stable_gains,
)
from delaysusp.analysis.quasipoly import QuasiPolynomial, quasi_polynomial_from_dde
from delaysusp.analysis.stability import analyze_delay_stability, quarter_car_stability
from delaysusp.model.quarter_car import PAPER_TABLE2, QuarterCar, quarter_car_dde

from ._independent import rhp_zero_count
from ._strategies import quarter_cars

CR_UNSTABLE = 1300.0  # section 4 of the paper


def _count(qp: QuasiPolynomial, tau: float) -> int:
    z = rhp_zero_count(qp.p, qp.q, tau)
    assert abs(z - round(z)) < 0.05, f"argument principle did not converge: {z}"
    return round(z)


def _segment_midpoints(result):
    edges = sorted({0.0, result.tau_max, *(sw.tau for sw in result.switches)})
    return [0.5 * (a + b) for a, b in zip(edges, edges[1:], strict=False) if b > a]


def test_paper_crossing_frequencies_cr_1300():
    # Section 4, after eq. (34): omega = 7.4156, 9.3384, 74.1631, 95.38042 rad/s.
    result = quarter_car_stability(PAPER_TABLE2.with_adjustable_damping(CR_UNSTABLE), 0.5)
    omegas = sorted(c.omega for c in result.crossings)
    np.testing.assert_allclose(omegas, [7.4156, 9.3384, 74.1631, 95.3804], atol=5e-4)


def test_crossing_phase_cos_theta():
    """With Q(i w) purely imaginary, eq. (23) gives cos(theta) = -c2 / c_r at every crossing.

    The paper prints cos(theta_i) = -0.7192 in eq. (35)-(38); -c2/c_r = -0.76923: a misprint.
    The signs of sin(theta) agree with the paper (<0, >0, <0, >0 for omega_1..omega_4).
    """
    result = quarter_car_stability(PAPER_TABLE2.with_adjustable_damping(CR_UNSTABLE), 0.5)
    for c in result.crossings:
        assert c.cos_theta == pytest.approx(-1000.0 / 1300.0, abs=1e-12)
        assert c.cos_theta**2 + c.sin_theta**2 == pytest.approx(1.0)
        assert math.cos(c.theta) == pytest.approx(c.cos_theta, abs=1e-12)
        assert math.sin(c.theta) == pytest.approx(c.sin_theta, abs=1e-12)
    signs = [np.sign(c.sin_theta) for c in sorted(result.crossings, key=lambda c: c.omega)]
    assert signs == [-1, 1, -1, 1]


def test_paper_critical_delay_and_window():
    # Section 4: critical delay 0.025 s, stable interval 0-0.025 s; 0.024/0.025 stable, 0.026 not.
    result = quarter_car_stability(PAPER_TABLE2.with_adjustable_damping(CR_UNSTABLE), 0.5)
    assert 0.025 < result.critical_delay < 0.026
    assert result.critical_delay == pytest.approx(0.025, abs=1e-3)
    assert result.stable_delay_intervals[0][0] == 0.0
    assert result.is_stable_at(0.024) and result.is_stable_at(0.025)
    assert not result.is_stable_at(0.026)
    # every crossing direction alternates from the highest frequency down (eq. 33)
    assert [c.direction for c in result.crossings] == [1, -1, 1, -1]


def test_cr_800_is_delay_independent():
    # Section 4: c_r = 800 N*s/m lies in the interval that is stable for every delay.
    result = quarter_car_stability(PAPER_TABLE2, 2.0)
    assert result.tau0_stable and result.delay_independent
    assert result.crossings == [] and result.critical_delay is None
    assert result.stable_delay_intervals == [(0.0, 2.0)]


@pytest.mark.parametrize("c2", [1000.0, 250.0, 3000.0])
def test_delay_independent_interval_is_zero_to_c2(c2):
    """F(w) = P_R^2 + (c2^2 - c_r^2) w^2 (k1 - (m1+m2) w^2)^2 (from eq. 19, 21):
    with P_R vanishing at the undamped natural frequencies, F has a positive root
    iff c_r >= c2. So the interval is [0, c2), open at c2 (double root at c_r = c2)."""
    car = QuarterCar(350.0, 40.0, 27_000.0, 254_000.0, c2, 0.0)
    result = quarter_car_stability(car, 0.5)
    (iv,) = result.delay_independent_gain
    assert iv.lo == 0.0 and iv.lo_closed
    assert iv.hi == pytest.approx(c2, rel=1e-9) and not iv.hi_closed


def test_no_base_damping_means_no_delay_independent_cr():
    car = QuarterCar(350.0, 40.0, 27_000.0, 254_000.0, 0.0, 500.0)
    assert quarter_car_stability(car, 0.5).delay_independent_gain == []


def test_windows_confirmed_by_argument_principle_cr_1300():
    """Every stable window and every unstable segment up to 0.5 s, by an independent root count."""
    car = PAPER_TABLE2.with_adjustable_damping(CR_UNSTABLE)
    result = quarter_car_stability(car, 0.5)
    qp = quasi_polynomial_from_dde(quarter_car_dde(car))
    assert len(result.stable_delay_intervals) == 4
    for lo, hi in result.stable_delay_intervals:
        assert _count(qp, 0.5 * (lo + hi)) == 0
    for tau in _segment_midpoints(result):
        assert _count(qp, tau) == result.unstable_roots_at(tau)


def test_repeated_roots_at_cr_equal_c2():
    result = quarter_car_stability(PAPER_TABLE2.with_adjustable_damping(1000.0), 0.5)
    assert result.crossings and all(c.repeated and c.direction == 0 for c in result.crossings)
    assert any("repeated root" in n for n in result.notes)
    # touching points split the stable range; none is asymptotically stable
    for c in result.crossings:
        for t in c.delays:
            assert not result.is_stable_at(t)


def test_scalar_delayed_feedback_closed_form():
    """x' = -a x(t - tau): D = s + a exp(-s tau), critical delay pi / (2 a), crossing at w = a."""
    a = 3.0
    result = analyze_delay_stability(QuasiPolynomial([0.0, 1.0], [a]), 5.0)
    (c,) = result.crossings
    assert c.omega == pytest.approx(a, rel=1e-14)
    assert result.critical_delay == pytest.approx(math.pi / (2 * a), rel=1e-14)
    assert c.direction == 1
    assert c.delays == pytest.approx(
        [(math.pi / 2 + 2 * k * math.pi) / a for k in range(len(c.delays))]
    )


def test_damped_scalar_closed_form():
    """x' = -b x - a x(t - tau), a > b: w = sqrt(a^2 - b^2), tau* = acos(-b/a) / w."""
    a, b = 2.0, 1.0
    result = analyze_delay_stability(QuasiPolynomial([b, 1.0], [a]), 3.0)
    w = math.sqrt(a * a - b * b)
    assert result.critical_delay == pytest.approx(math.acos(-b / a) / w, rel=1e-13)


def test_delay_independent_scalar_is_closed_at_b():
    """x' = -b x - g x(t - tau) is stable for every delay iff 0 <= g <= b (F = w^2 at g = b)."""
    (iv,) = delay_independent_gain_intervals(np.array([2.0, 1.0]), np.array([1.0]))
    assert iv.lo == 0.0 and iv.hi == pytest.approx(2.0) and iv.hi_closed


def test_zero_delay_gain_boundary_is_exact():
    # s^2 + s + (g - 2): Hurwitz iff g > 2
    (iv,) = zero_delay_stable_gains(np.array([-2.0, 1.0, 1.0]), np.array([1.0]))
    assert iv.lo == 2.0 and not iv.lo_closed and math.isinf(iv.hi)


def test_unstable_at_zero_delay_with_delay_window():
    """s^2 + 0.1 s + 1 - 0.5 s exp(-s tau): unstable at tau = 0, stabilised by delay."""
    qp = QuasiPolynomial([1.0, 0.1, 1.0], [0.0, -0.5])
    result = analyze_delay_stability(qp, 10.0)
    assert not result.tau0_stable and result.critical_delay == 0.0
    assert any("unstable at tau = 0" in n for n in result.notes)
    assert result.stable_delay_intervals, "delay stabilises this oscillator"
    for tau in _segment_midpoints(result):
        assert _count(qp, tau) == result.unstable_roots_at(tau)


def test_q_vanishing_on_axis_is_flagged():
    # P = (s^2 + 1)(s + 1), Q = 0.5 (s^2 + 1): +-i is a root for every delay
    p = np.polynomial.polynomial.polymul([1.0, 0.0, 1.0], [1.0, 1.0])
    qp = QuasiPolynomial(p, [0.5, 0.0, 0.5])
    result = analyze_delay_stability(qp, 2.0)
    assert any("Q(i omega) = 0" in n for n in result.notes)
    assert result.stable_delay_intervals == []


def test_tau_max_must_be_positive():
    with pytest.raises(ValueError, match="tau_max"):
        quarter_car_stability(PAPER_TABLE2, 0.0)


# wider than the other tests' cars: the exact analysis must hold well outside passenger cars
cars = quarter_cars(
    sprung_mass=(150, 800),
    unsprung_mass=(20, 120),
    suspension_stiffness=(1e4, 1e5),
    tire_stiffness=(1e5, 6e5),
    base_damping=(100, 4000),
    adjustable_damping=(0, 8000),
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(car=cars, tau_max=st.floats(0.02, 0.4))
def test_random_cars_root_count_matches_argument_principle(car, tau_max):
    """On random quarter cars: RHP root count from the crossing analysis equals the
    argument-principle count at the midpoint of every segment between switches."""
    result = quarter_car_stability(car, tau_max)
    qp = quasi_polynomial_from_dde(quarter_car_dde(car))
    mids = _segment_midpoints(result)
    # bounded work per example: the first few segments and the last
    for tau in mids[:4] + mids[-1:]:
        assert _count(qp, tau) == result.unstable_roots_at(tau)
    for lo, hi in result.stable_delay_intervals:
        assert _count(qp, 0.5 * (lo + hi)) == 0
    # the delay-independent verdict agrees with the c_r interval (away from its
    # boundary, which is known to round-off only: c_r = c2 exactly is the boundary here)
    cr = car.adjustable_damping
    if all(abs(cr - iv.hi) > 1e-9 * cr for iv in result.delay_independent_gain):
        inside = any(cr in iv for iv in result.delay_independent_gain)
        assert inside == result.delay_independent


# -- issue 11: any delay range in bounded work ------------------------------------------

CAR_1300 = PAPER_TABLE2.with_adjustable_damping(CR_UNSTABLE)


def test_long_delay_range_is_cut_where_stability_cannot_return():
    """tau_max = 1e9 s listed every one of ~3e10 switches (12 GB); now it stops where the
    count can no longer reach 0, and every window is still there."""
    import delaysusp.analysis.stability as st

    long = quarter_car_stability(CAR_1300, 1e9)
    short = quarter_car_stability(CAR_1300, 0.5)
    assert long.delays_truncated and long.windows_complete
    assert len(long.switches) <= st.MAX_LISTED_SWITCHES
    assert long.listed_up_to < 1.0
    assert long.stable_delay_intervals == short.stable_delay_intervals
    assert long.critical_delay == short.critical_delay
    # the JSON says where the list stops; the recorded keys are all still there
    d = long.to_dict()
    assert d["delays_truncated"] is True and d["stable_windows_complete"] is True
    assert d["delays_listed_up_to"] == long.listed_up_to
    assert set(short.to_dict()) < set(d)
    assert all(c["delays_truncated"] for c in d["crossings"])
    assert sum(c.delay_count for c in long.crossings) > 2e10
    assert any("no stable window is missed" in n for n in long.notes)
    # a short range is listed in full and says nothing new (the recorded outputs)
    assert not short.delays_truncated and "delays_truncated" not in short.to_dict()


def test_closed_form_count_equals_the_listed_switches():
    """unstable_roots_at from the floor formula equals the switch list, at and between
    the switch delays themselves (ties decided by the listed delays)."""
    full = quarter_car_stability(CAR_1300, 30.0)  # ~900 switches: listed in full
    assert not full.delays_truncated
    cut = quarter_car_stability(CAR_1300, 1e9)
    taus = sorted({sw.tau for sw in full.switches})
    for t in taus:
        after = [sw for sw in full.switches if sw.tau == t][-1].unstable_roots_after
        assert full.unstable_roots_at(t) == after == cut.unstable_roots_at(t)
        assert not full.is_stable_at(t) and not cut.is_stable_at(t)
    rng = np.random.default_rng(0)
    for t in rng.uniform(0.0, 30.0, 200):
        listed = full.unstable_roots_tau0
        for sw in full.switches:
            if sw.tau <= t:
                listed = sw.unstable_roots_after
        assert cut.unstable_roots_at(t) == listed
        assert cut.is_stable_at(t) == (listed == 0)


def test_count_at_astronomical_delays():
    """Beyond 2**52 periods the count is exact rational arithmetic, never an overflow."""
    a = quarter_car_stability(CAR_1300, 1e300)
    n = a.unstable_roots_at(1e300)
    assert isinstance(n, int) and n > 10**300
    assert not a.is_stable_at(1e300) and not a.is_stable_at(1e12)
    assert not a.is_stable_at(1.7e308)  # more periods than a float holds (was OverflowError)
    assert quarter_car_stability(PAPER_TABLE2, 1.0).is_stable_at(1.7e308)  # c_r = 800: always
    # the floor formula itself: 2 (N1 - N2 + N3 - N4) with N_i ~ tau omega_i / 2 pi
    expected = 2 * sum(c.direction * c.omega for c in a.crossings) * 1e12 / (2 * math.pi)
    assert a.unstable_roots_at(1e12) == pytest.approx(expected, rel=1e-9)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    car=cars | cars.map(lambda c: c.with_adjustable_damping(c.base_damping)),
    factor=st.floats(1.0, 1e6),
)
@example(  # c_r = c2 with a triple root of F: +1, 0 and -1 at 7.7805 rad/s cancel
    car=QuarterCar(
        sprung_mass=150.0,
        unsprung_mass=20.5,
        suspension_stiffness=10000.0,
        tire_stiffness=100000.0,
        base_damping=3592.0,
        adjustable_damping=3592.0,
    ),
    factor=1.0,
)
def test_no_stable_window_after_the_listing_horizon(car, factor):
    """The bound behind the cut: past the horizon at least one root stays unstable."""
    result = quarter_car_stability(car, 1e9)
    assert len(result.switches) <= 10_000
    if not result.delays_truncated:
        return
    # the count drifts by 2 sum(direction * omega) / 2 pi per second of delay
    drift = sum(c.direction * c.omega for c in result.crossings)
    if drift > 1e-6 * max(c.omega for c in result.crossings):
        assert result.windows_complete
        assert result.unstable_roots_at(result.listed_up_to * factor) > 0
    elif not any(c.direction for c in result.crossings):
        # only touching pairs (c_r = c2): the count never changes, marginal points go on
        assert not result.windows_complete
        assert result.unstable_roots_at(result.listed_up_to * factor) == result.unstable_roots_tau0
    else:  # crossings that cancel (a triple root of F at c_r = c2): windows may come back
        assert not result.windows_complete


def test_switch_limit_cuts_the_list_and_says_so(monkeypatch):
    """When even the no-return delay needs too many switches, the list stops at the limit;
    the windows after it are declared unknown, the counts stay exact."""
    import delaysusp.analysis.stability as st

    monkeypatch.setattr(st, "MAX_LISTED_SWITCHES", 5)
    a = quarter_car_stability(CAR_1300, 1.0)
    assert a.delays_truncated and not a.windows_complete
    assert len(a.switches) <= 5 and a.listed_up_to < 1.0
    assert any("stable windows beyond it are not listed" in n for n in a.notes)
    assert a.to_dict()["stable_windows_complete"] is False
    monkeypatch.setattr(st, "MAX_LISTED_SWITCHES", 10_000)
    full = quarter_car_stability(CAR_1300, 1.0)
    for t in np.linspace(0.0, 1.0, 301):
        assert a.unstable_roots_at(t) == full.unstable_roots_at(t)
    assert a.stable_delay_intervals[0] == full.stable_delay_intervals[0]


def test_stability_at_delays_beyond_tau_max():
    a = quarter_car_stability(CAR_1300, 0.03)
    assert a.is_stable_at(0.1) == quarter_car_stability(CAR_1300, 0.5).is_stable_at(0.1)
    with pytest.raises(ValueError, match="tau"):
        a.is_stable_at(-1.0)
    with pytest.raises(ValueError, match="tau"):
        a.unstable_roots_at(math.inf)


def test_vectorised_counts_equal_the_scalar_ones():
    a = quarter_car_stability(CAR_1300, 1e9)
    full = quarter_car_stability(CAR_1300, 30.0)
    taus = np.concatenate(
        [[0.0], [sw.tau for sw in full.switches], np.random.default_rng(1).uniform(0, 1e3, 500)]
    )
    many = a.unstable_roots_at_many(taus)
    assert many.dtype == np.int64
    assert many.tolist() == [a.unstable_roots_at(float(t)) for t in taus]
    huge = a.unstable_roots_at_many([1e300, 1.0])
    assert huge.dtype == object and huge[0] == a.unstable_roots_at(1e300)
