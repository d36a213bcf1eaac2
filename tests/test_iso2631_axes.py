"""ISO 2631-1 weightings for several axes (issue #13): W_k, W_d, W_e, factors, total values."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from delaysusp.cli import main
from delaysusp.signals import comfort
from delaysusp.signals.modal_filter import modal_filter

# W_d (horizontal) weighting factors of ISO 2631-1:1997 Table 3 at the nominal
# one-third-octave frequencies [Hz], as reproduced (x 1/1000) in the lookup table
# of a public ISO 2631-1 / VDI 2057 script ("iso_weighting.py" of a
# road-condition analysis tool, found with the search tool). The reproduction has
# transcription scatter of up to ~1.5 % against the analogue definition (e.g.
# 0.0987 at 0.125 Hz, 0.127 at 16 Hz), hence rel = 2 %; bands below 0.5 Hz, where
# its values scatter most, are left out.
ISO_2631_WD = {
    0.5: 0.854,
    0.63: 0.944,
    0.8: 0.991,
    1.0: 1.011,
    1.25: 1.007,
    1.6: 0.971,
    2.0: 0.891,
    2.5: 0.773,
    3.15: 0.640,
    4.0: 0.514,
    5.0: 0.408,
    6.3: 0.323,
    8.0: 0.255,
    10.0: 0.202,
    12.5: 0.160,
    16.0: 0.127,
    20.0: 0.100,
    25.0: 0.0796,
    31.5: 0.0630,
    40.0: 0.0496,
    50.0: 0.0387,
    63.0: 0.0295,
    80.0: 0.0213,
}

# ISO 8041:2005 reference values of |W| at the reference frequency 100 rad/s
# (15.915 Hz), four or more significant digits, as listed by ZETLAB's
# "Frequency weighting functions" page (zetlab.com/en/shop/virtual-devices/
# frequency-weighting-functions).
ISO_8041_AT_100_RAD_S = {"W_d": 0.1261, "W_e": 0.06287}


@pytest.mark.parametrize("f,gain", sorted(ISO_2631_WD.items()))
def test_wd_gain_matches_a_reproduction_of_the_standards_table(f, gain):
    assert abs(comfort.frequency_weighting(f, "W_d")) == pytest.approx(gain, rel=0.02)


@pytest.mark.parametrize("name,gain", sorted(ISO_8041_AT_100_RAD_S.items()))
def test_gain_at_the_iso_8041_reference_frequency(name, gain):
    # four significant digits in the source: 5e-4 relative covers the rounding
    f = 100.0 / (2 * math.pi)
    assert abs(comfort.frequency_weighting(f, name)) == pytest.approx(gain, rel=5e-4)


@pytest.mark.parametrize("f", [4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0])
def test_we_is_a_velocity_weighting_above_a_few_hertz(f):
    # W_e's a-v transition at f3 = f4 = 1 Hz: |W_e| -> 1 Hz / f, while the
    # 100 Hz low pass is still near 1 (ISO 2631-1 Annex A; Table 3's W_e column
    # reads 0.125 at 8 Hz, 0.0625 at 16 Hz)
    assert abs(comfort.frequency_weighting(f, "W_e")) == pytest.approx(1.0 / f, rel=0.02)


@pytest.mark.parametrize("f", [0.1, 0.5, 1.0, 3.15, 10.0, 40.0])
def test_we_is_wd_an_octave_down_apart_from_the_band_limits(f):
    # an independent check of the a-v transition scaling: W_e(f) / H_b(f) = W_d(2f) / H_b(2f)
    def band(x):
        s = 2j * np.pi * x
        w1, w2, q = 2 * np.pi * 0.4, 2 * np.pi * 100.0, 1 / math.sqrt(2)
        return s**2 / (s**2 + w1 * s / q + w1**2) * w2**2 / (s**2 + w2 * s / q + w2**2)

    we = comfort.frequency_weighting(f, "W_e") / band(f)
    wd = comfort.frequency_weighting(2 * f, "W_d") / band(2 * f)
    assert we == pytest.approx(wd, rel=1e-12)


def test_wk_is_unchanged():
    # the formula before the generalisation, written out from WK_PARAMETERS
    p = comfort.WK_PARAMETERS
    w = {k: 2 * math.pi * p[k] for k in ("f1", "f2", "f3", "f4", "f5", "f6")}
    q1 = p["Q1"]
    num = np.polymul(
        np.polymul([1.0, 0.0, 0.0], [w["f2"] ** 2]),
        np.polymul(
            [1.0 / w["f3"], 1.0],
            (w["f5"] / w["f6"]) ** 2 * np.array([1 / w["f5"] ** 2, 1 / (p["Q5"] * w["f5"]), 1.0]),
        ),
    )
    den = np.polymul(
        np.polymul([1.0, w["f1"] / q1, w["f1"] ** 2], [1.0, w["f2"] / q1, w["f2"] ** 2]),
        np.polymul(
            [1 / w["f4"] ** 2, 1 / (p["Q4"] * w["f4"]), 1.0],
            [1 / w["f6"] ** 2, 1 / (p["Q6"] * w["f6"]), 1.0],
        ),
    )
    n, d = comfort.weighting_transfer_function("W_k")
    np.testing.assert_allclose(n, num, rtol=1e-12, atol=0)
    np.testing.assert_allclose(d, den, rtol=1e-12, atol=0)
    n2, d2 = comfort.wk_transfer_function()
    assert np.array_equal(n, n2) and np.array_equal(d, d2)
    assert comfort.WEIGHTINGS["W_k"] is comfort.WK_PARAMETERS


def test_cached_transfer_function_is_not_shared_mutable():
    n, _ = comfort.weighting_transfer_function("W_e")
    n[:] = 0.0
    assert np.any(comfort.weighting_transfer_function("W_e")[0])


@pytest.mark.parametrize("name", ["W_k", "W_d", "W_e"])
@pytest.mark.parametrize("f", [0.8, 2.5, 6.3])
def test_sine_through_each_filter_has_rms_gain_times_amplitude_over_sqrt2(name, f):
    dt, amplitude = 1.0 / 500.0, 2.0
    t = np.arange(int(40.0 / dt)) * dt
    a = amplitude * np.sin(2 * np.pi * f * t)
    y = modal_filter(*comfort.weighting_modes(name), a, dt)
    # after the transient (0.4 Hz high pass, Q 0.71: e-folding ~0.6 s), whole periods
    periods = int(20.0 * f)
    tail = y[-int(round(periods / f / dt)) :]
    expected = abs(comfort.frequency_weighting(f, name)) * amplitude / math.sqrt(2)
    # FOH of a sine sampled at 500 Hz: interpolation error ~ (2 pi f dt)^2 / 12 < 1e-4
    assert float(np.sqrt(np.mean(tail**2))) == pytest.approx(expected, rel=2e-3)


@pytest.mark.parametrize("name", ["W_k", "W_d", "W_e"])
def test_modal_filter_matches_scipy_for_every_weighting(name):
    # the analogue reference (lsim) to 1e-9; scipy's own FOH discretisation (dlsim)
    # to 1e-7: cont2discrete on the controller canonical form carries ~1e-8 itself
    sps = pytest.importorskip("scipy.signal")
    dt = 2e-3
    rng = np.random.default_rng(3)
    t = np.arange(int(8.0 / dt)) * dt
    a = np.sin(2 * np.pi * 0.9 * t) + 0.2 * rng.normal(size=t.size)
    a[0] = 0.0  # dlsim's zero state is the shifted FOH state x - Gamma2 u: rest only if u[0] = 0
    *sysd, _ = sps.cont2discrete(
        sps.tf2ss(*comfort.weighting_transfer_function(name)), dt, method="foh"
    )
    _, y, _ = sps.dlsim((*sysd, dt), a)
    ref = float(np.sqrt(np.mean(y[:, 0] ** 2)))
    assert comfort.weighted_rms_fast(a, dt, weighting=name) == pytest.approx(ref, rel=1e-7)
    exact = comfort.weighted_rms(a, dt, weighting=name)
    assert comfort.weighted_rms_fast(a, dt, weighting=name) == pytest.approx(exact, rel=1e-9)
    smooth = np.sin(2 * np.pi * 0.9 * t) + 0.3 * np.sin(2 * np.pi * 7.0 * t)
    ref = comfort.weighted_rms(smooth, dt, weighting=name)
    assert comfort.weighted_rms_fast(smooth, dt, weighting=name) == pytest.approx(ref, rel=1e-9)


def test_unknown_weighting_is_refused():
    with pytest.raises(ValueError, match="weighting must be one of"):
        comfort.frequency_weighting(1.0, "W_z")
    with pytest.raises(ValueError, match="weighting must be one of"):
        comfort.weighted_rms_fast(np.ones(10), 0.01, weighting="W_z")


def test_point_vibration_total_value_on_known_inputs():
    aw = {"z": 0.3, "r_y": 0.5, "r_x": 0.2}  # [m/s^2], [rad/s^2], [rad/s^2]
    expected = math.sqrt(0.3**2 + (0.40 * 0.5) ** 2 + (0.63 * 0.2) ** 2)
    assert comfort.point_vibration_total_value(aw) == pytest.approx(expected, rel=1e-15)
    assert comfort.point_vibration_total_value({"x": 3.0, "y": 4.0}) == pytest.approx(5.0)
    assert comfort.point_vibration_total_value({"z": 2.0}, {"z": 1.4}) == pytest.approx(2.8)
    assert comfort.overall_vibration_total_value([3.0, 4.0, 12.0]) == pytest.approx(13.0)
    with pytest.raises(ValueError, match="no multiplying factor"):
        comfort.point_vibration_total_value({"q": 1.0})
    with pytest.raises(ValueError):
        comfort.point_vibration_total_value({"z": -1.0})
    with pytest.raises(ValueError):
        comfort.overall_vibration_total_value([1.0, math.nan])


def test_seat_factors_are_the_standards():
    assert comfort.SEAT_COMFORT_FACTORS == {
        "x": 1.0,
        "y": 1.0,
        "z": 1.0,
        "r_x": 0.63,
        "r_y": 0.40,
        "r_z": 0.20,
    }


def test_seat_axis_by_name():
    assert comfort.seat_axis("body_acceleration") == "z"
    assert comfort.seat_axis("seat_acceleration") == "z"
    assert comfort.seat_axis("pitch_acceleration") == "r_y"
    assert comfort.seat_axis("cab_roll_acceleration") == "r_x"
    assert comfort.seat_axis("front_left_tire_load") is None


def test_full_car_json_weights_roll_with_we(capsys):
    code = main(
        [
            "simulate",
            "--model",
            "full-car",
            "--tau",
            "0.01",
            "--duration",
            "3",
            "--road",
            "bump",
            "--side",
            "left",
            "--json",
        ]
    )
    assert code == 0
    c = json.loads(capsys.readouterr().out)["comfort"]
    assert set(c) >= {"weighted_rms", "factors", "point_vtv", "weighting"}
    assert c["weighting"] == {
        "body_acceleration": "W_k",
        "pitch_acceleration": "W_e",
        "roll_acceleration": "W_e",
    }
    assert c["factors"]["roll_acceleration"] == 0.63
    assert c["factors"]["pitch_acceleration"] == 0.40
    aw = c["weighted_rms"]
    assert aw["roll_acceleration"] > 0.0  # the left-only bump rolls the body
    expected = math.sqrt(
        aw["body_acceleration"] ** 2
        + (0.40 * aw["pitch_acceleration"]) ** 2
        + (0.63 * aw["roll_acceleration"]) ** 2
    )
    assert c["point_vtv"] == pytest.approx(expected, rel=1e-12)


def test_system_result_comfort_is_the_reference_filter_on_its_series():
    pytest.importorskip("scipy.signal")
    from delaysusp.model.roads import SpeedBump
    from delaysusp.model.vehicle import preset
    from delaysusp.simulation.system import simulate_system

    dde = preset("half-car").dde
    r = simulate_system(dde, 0.01, SpeedBump(), 2.0, road_input="all")
    assert r.comfort is not None
    for name, w in r.comfort.weighting.items():
        ref = comfort.weighted_rms(r.signals[name], r.dt, weighting=w)
        assert r.comfort.weighted_rms[name] == pytest.approx(ref, rel=1e-6)
    assert r.to_dict()["comfort"]["point"] == {
        "z": "body_acceleration",
        "r_y": "pitch_acceleration",
    }
    kept = simulate_system(dde, 0.01, SpeedBump(), 2.0, road_input="all", output_series=False)
    assert kept.comfort is None and kept.to_dict()["comfort"] is None
