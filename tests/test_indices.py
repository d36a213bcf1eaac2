"""Performance indices: RMS, peak, road-holding ratio, envelope growth rate."""

import numpy as np
import pytest

from delaysusp.model.quarter_car import PAPER_TABLE2
from delaysusp.model.roads import SineRoad
from delaysusp.signals.indices import envelope_growth_rate, peak, rms, tire_load_ratio
from delaysusp.simulation.simulate import simulate


def test_rms_of_sine_over_whole_periods():
    t = np.linspace(0, 3.0, 30001)
    assert rms(t, 2.0 * np.sin(2 * np.pi * 2 * t)) == pytest.approx(2 / np.sqrt(2), rel=1e-6)
    assert rms(t, np.full_like(t, -3.0)) == pytest.approx(3.0)
    assert peak([1.0, -4.0, 2.0]) == 4.0


def test_rms_rejects_bad_input():
    with pytest.raises(ValueError):
        rms([0.0], [1.0])
    with pytest.raises(ValueError):
        rms([1.0, 1.0], [1.0, 2.0])
    with pytest.raises(ValueError):
        tire_load_ratio(1.0, 0.0)


@pytest.mark.parametrize("sigma", [-0.7, -0.05, 0.2])
def test_envelope_growth_rate_synthetic(sigma):
    t = np.linspace(0, 10, 20001)
    y = np.exp(sigma * t) * np.sin(60 * t + 0.3)
    assert envelope_growth_rate(t, y, 1.0) == pytest.approx(sigma, rel=1e-3, abs=1e-5)
    with pytest.raises(ValueError):
        envelope_growth_rate(t[:10], y[:10])


def test_kernel_indices_equal_series_indices():
    """On-the-fly Simpson RMS and peak agree with indices computed from the series."""
    car = PAPER_TABLE2.with_adjustable_damping(1300.0)
    r = simulate(car, 0.02, SineRoad(0.01, 1.7, 0.1), 3.0, dt=2e-4)
    for name in ("body_acceleration", "suspension_travel", "tire_load"):
        y = r.signals[name]
        assert r.rms[name] == pytest.approx(rms(r.t, y), rel=1e-5)
        assert r.peak[name] == pytest.approx(peak(y), rel=1e-4)
    assert r.tire_load_ratio == pytest.approx(r.rms["tire_load"] / car.static_tire_load)
    assert r.tire_load_peak_ratio == pytest.approx(r.peak["tire_load"] / car.static_tire_load)
    # tire load is k1 (z1 - q), travel z2 - z1 (section 4 of the paper)
    s = r.signals
    load = car.tire_stiffness * (s["z1"] - s["road_displacement"])
    np.testing.assert_allclose(s["tire_load"], load)
    np.testing.assert_allclose(s["suspension_travel"], s["z2"] - s["z1"])
