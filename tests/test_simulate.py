"""simulate / simulate_batch against an independent method-of-steps reference and the paper."""

import json
import math

import numpy as np
import pytest

from delaysusp.analysis.quasipoly import quasi_polynomial_from_dde
from delaysusp.model.outputs import OUTPUT_NAMES
from delaysusp.model.quarter_car import PAPER_TABLE2, quarter_car_dde
from delaysusp.model.roads import PAPER_FIT_BUMP, PAPER_FIT_DURATION, ISO8608Road, SpeedBump
from delaysusp.signals.indices import envelope_growth_rate
from delaysusp.simulation._mos import method_of_steps
from delaysusp.simulation.batch import simulate_batch
from delaysusp.simulation.simulate import simulate

# The paper's section-4 cases: c_r = 800 (delay-independent, Table 3) and 1300 (Table 4)
PAPER_CASES = [(800.0, 0.0, 5.0), (800.0, 0.4, 5.0), (1300.0, 0.024, 5.0), (1300.0, 0.025, 5.0)]


def _reference(cr, tau, T, road):
    dde = quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(cr))
    # rtol 1e-10 is four decades tighter than the 1e-4 the tests ask of RK4
    return method_of_steps(
        dde, tau, road.displacement, T, breakpoints=road.breakpoints(T), rtol=1e-10, atol=1e-12
    )


@pytest.mark.parametrize(
    ("cr", "tau", "T"), [*PAPER_CASES, pytest.param(1300.0, 0.026, 20.0, marks=pytest.mark.slow)]
)
def test_default_step_matches_method_of_steps(cr, tau, T):
    """RMS with the automatic step within 1e-4 of solve_ivp (DOP853, rtol 1e-10)."""
    road = SpeedBump()
    r = simulate(PAPER_TABLE2.with_adjustable_damping(cr), tau, road, T)
    ref = _reference(cr, tau, T, road)
    got = np.array([r.rms[k] for k in OUTPUT_NAMES])
    np.testing.assert_allclose(got, ref.rms, rtol=1e-4)
    # and the series, pointwise, relative to their range
    xr = ref.state(r.t[::50]).T
    x = np.stack([r.signals[k] for k in ("z1", "z2", "z1_dot", "z2_dot")], 1)[::50]
    assert np.max(np.abs(x - xr) / np.max(np.abs(xr), axis=0)) < 1e-4


def _rightmost_root(tau):
    qp = quasi_polynomial_from_dde(quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(1300.0)))
    s = 95.38j  # the crossing frequency of the critical delay
    for _ in range(60):
        s = s - qp(s, tau) / qp.derivative_s(s, tau)
    assert abs(qp(s, tau)) < 1e-6 * abs(qp.P(s))
    return s


@pytest.mark.parametrize("tau", [0.025, 0.026])
def test_envelope_growth_equals_rightmost_root(tau):
    """Decay (0.025 s) or growth (0.026 s) of the response = Re of the rightmost root, within 1%."""
    s = _rightmost_root(tau)
    r = simulate(PAPER_TABLE2.with_adjustable_damping(1300.0), tau, SpeedBump(), 12.0)
    rate = envelope_growth_rate(r.t, r.signals["tire_load"], 4.0)
    assert np.sign(rate) == np.sign(s.real) == (1 if tau > 0.02567 else -1)
    assert rate == pytest.approx(s.real, rel=0.01)


def test_paper_tables_3_and_4_with_fitted_bump():
    """Tables 3-4 of the paper (RMS) with L = 0.3 m, h = 0.0457 m, 10 s window: within 2.5 %."""
    paper = {
        (800.0, 0.0): (0.7554, 0.0036, 381.3165),
        (800.0, 0.4): (0.7260, 0.0061, 588.0177),
        (800.0, 0.8): (0.6731, 0.0046, 587.2757),
        (800.0, 1.2): (0.6896, 0.0053, 587.3433),
        (1300.0, 0.024): (1.0021, 0.0038, 503.2406),
        (1300.0, 0.025): (1.3084, 0.0047, 841.0821),
        (1300.0, 0.026): (9.3393, 0.0317, 7747.0),
    }
    cars = [PAPER_TABLE2.with_adjustable_damping(cr) for cr, _ in paper]
    taus = [tau for _, tau in paper]
    b = simulate_batch(cars, taus, PAPER_FIT_BUMP, PAPER_FIT_DURATION)
    got = np.stack([b.rms[k] for k in OUTPUT_NAMES], 1)
    want = np.array(list(paper.values()))
    # travel is printed with 0.1 mm resolution in the paper: allow half a digit
    np.testing.assert_allclose(got[:, [0, 2]], want[:, [0, 2]], rtol=0.025)
    np.testing.assert_allclose(got[:, 1], want[:, 1], rtol=0.025, atol=5e-5)


def test_batch_equals_single_runs_and_threads_agree():
    road = SpeedBump()
    cars = [PAPER_TABLE2.with_adjustable_damping(c) for c in (600.0, 1000.0, 1300.0)]
    taus = [0.01, 0.02, 0.025]
    b = simulate_batch(cars, taus, road, 2.0, chunk=1)
    b1 = simulate_batch(cars, taus, road, 2.0, workers=1)
    assert b.results is None
    for i, (car, tau) in enumerate(zip(cars, taus, strict=True)):
        r = simulate(car, tau, road, 2.0, dt=b.dt[i], output_series=False)
        assert r.t.size == 0 and r.signals == {}
        for k in OUTPUT_NAMES:
            assert b.rms[k][i] == pytest.approx(r.rms[k], rel=1e-12)
            assert b1.rms[k][i] == b.rms[k][i]
    # one car, many delays; series on request
    bs = simulate_batch(cars[2], [0.0, 0.026], road, 1.0, output_series=True)
    assert len(bs) == 2 and bs.results[1].tau == 0.026 and bs.results[1].t.size > 0
    json.dumps(bs.to_dict())
    with pytest.raises(ValueError):
        simulate_batch(cars, [0.1, 0.2], road, 1.0)


def test_divergence_reported_and_json_clean():
    car = PAPER_TABLE2.with_adjustable_damping(1300.0)
    r = simulate(car, 0.03, SpeedBump(), 60.0, state_bound=10.0)
    assert r.diverged and 0 < r.diverged_at < 60.0
    assert r.t[-1] <= r.diverged_at
    d = r.to_dict()
    text = json.dumps(d, allow_nan=False)
    assert '"diverged": true' in text
    ok = simulate(car, 0.02, SpeedBump(), 2.0)
    assert not ok.diverged and ok.to_dict()["diverged_at"] is None


def test_history_and_zero_delay_and_random_road():
    car = PAPER_TABLE2
    r = simulate(car, 0.0, ISO8608Road("B", speed_m_s=20.0, seed=2), 2.0)
    assert not r.diverged and r.rms["body_acceleration"] > 0
    free = simulate(car, 0.1, SpeedBump(height=0.0), 2.0, history=[0.0, 0.01, 0.0, 0.0])
    assert free.signals["z2"][0] == 0.01 and free.rms["suspension_travel"] > 0
    with pytest.raises(ValueError):
        simulate(car, -1.0, SpeedBump(), 1.0)
    with pytest.raises(ValueError):
        simulate(car, 0.1, SpeedBump(), 0.0)


def test_step_beyond_rk4_stability_is_refused_with_the_limit():
    """Issue 11: a stable car must not be reported DIVERGED because the user's dt is too big."""
    from delaysusp.simulation.integrate import RK4_STABILITY_LIMIT, fastest_mode

    car = PAPER_TABLE2.with_adjustable_damping(800.0)
    omega = fastest_mode(quarter_car_dde(car))
    # the fastest mode is the wheel hop, sqrt((k1 + k2) / m1) up to damping: independent estimate
    assert omega == pytest.approx(
        math.sqrt((car.tire_stiffness + car.suspension_stiffness) / car.unsprung_mass), rel=0.2
    )
    limit = RK4_STABILITY_LIMIT / omega
    with pytest.raises(ValueError, match=r"stability limit.*use dt <= "):
        simulate(car, 0.02, SpeedBump(), 2.0, dt=1.05 * limit)
    ok = simulate(car, 0.0, SpeedBump(), 5.0, dt=0.9 * limit)
    assert not ok.diverged  # just inside the limit, RK4 is stable and so is the car
