"""The notebook API of issue 10 item 5: constructors, unit-named keywords, guarded
arguments, short reprs and ``.plot()`` methods of the model, analysis and signals layers."""

from __future__ import annotations

import json

import numpy as np
import pytest

from delaysusp.analysis.chart import stability_chart
from delaysusp.model.axes import Axis, parse_axis
from delaysusp.model.quarter_car import PAPER_TABLE2, QuarterCar
from delaysusp.model.roads import ISO8608Road, ProfileRoad, SpeedBump
from delaysusp.signals.comfort import MAX_DT, weighted_rms, weighted_rms_fast
from delaysusp.signals.timefreq import spectrogram, wavelet_scalogram

from ._golden import run_cli

# Table 2 of Wang, Luo & Zhang (2023), typed out again (not read from the package).
TABLE2 = dict(
    sprung_mass=350.0,
    unsprung_mass=40.0,
    suspension_stiffness=27_000.0,
    tire_stiffness=254_000.0,
    base_damping=1_000.0,
)


# --- one documented default for c_r ------------------------------------------------


def test_paper_constructor_is_table_2_with_the_given_cr():
    assert QuarterCar.paper(1300.0) == QuarterCar(**TABLE2, adjustable_damping=1300.0)
    assert QuarterCar.paper(adjustable_damping=0.0).adjustable_damping == 0.0


def test_paper_default_cr_is_800_like_the_preset():
    assert QuarterCar.paper() == PAPER_TABLE2
    assert PAPER_TABLE2.adjustable_damping == 800.0


def test_plain_constructor_default_cr_is_zero_and_documented():
    assert QuarterCar(**TABLE2).adjustable_damping == 0.0
    doc = QuarterCar.__doc__
    assert "Default 0" in doc and "800" in doc


def test_paper_constructor_validates_cr():
    with pytest.raises(ValueError, match="adjustable_damping"):
        QuarterCar.paper(-1.0)


def test_cli_model_defaults_are_the_paper_car():
    # the CLI with no model flag analyses QuarterCar.paper() (c_r = 800)
    out = json.loads(run_cli(["stability", "--tau-max", "0.1", "--json"]))
    assert out["model"] == QuarterCar.paper().to_dict()


# --- speeds carry their unit ---------------------------------------------------------


@pytest.mark.parametrize("road", [SpeedBump, ISO8608Road])
def test_old_speed_keyword_fails_loudly(road):
    with pytest.raises(TypeError, match="speed"):
        road(speed=10.0)


def test_profile_road_refuses_the_old_speed_keyword():
    with pytest.raises(TypeError, match="speed"):
        ProfileRoad([0.0, 1.0], [0.0, 0.01], speed=10.0)


@pytest.mark.parametrize(
    "road,kw",
    [
        (SpeedBump, {}),
        (ISO8608Road, {"road_class": "D", "seed": 3}),
        (ProfileRoad, {"distance": [0.0, 1.0, 2.0], "height": [0.0, 0.01, 0.0]}),
    ],
)
def test_at_kmh_converts_km_per_h_to_m_per_s(road, kw):
    r = road.at_kmh(36.0, **kw)
    assert r.speed_m_s == pytest.approx(10.0, rel=1e-15)
    assert r.speed_kmh == pytest.approx(36.0, rel=1e-15)
    assert road.at_kmh(90.0, **kw).speed_m_s == pytest.approx(25.0, rel=1e-15)


def test_the_bump_default_is_the_papers_10_kmh():
    assert SpeedBump().speed_kmh == pytest.approx(10.0, rel=1e-15)
    assert SpeedBump.at_kmh(10.0) == SpeedBump()


def test_at_kmh_refuses_two_speeds_and_bad_speeds():
    with pytest.raises(TypeError, match="once"):
        SpeedBump.at_kmh(10.0, speed_m_s=3.0)
    with pytest.raises(ValueError, match="speed_kmh"):
        SpeedBump.at_kmh(-10.0)


@pytest.mark.parametrize("road", [SpeedBump, ISO8608Road, ProfileRoad])
def test_speed_docstrings_give_the_unit(road):
    assert "speed_m_s : float\n        Vehicle speed" in road.__doc__
    assert "[m/s]" in road.__doc__.split("speed_m_s : float")[1].splitlines()[1]


# --- a sampling rate where the time step belongs --------------------------------------


def _sine_record(fs=500.0, f=5.0, seconds=20.0):
    t = np.arange(0.0, seconds, 1.0 / fs)
    return 2.0 * np.sin(2.0 * np.pi * f * t)


@pytest.mark.parametrize("rms", [weighted_rms, weighted_rms_fast])
def test_weighted_rms_refuses_a_sampling_rate_for_dt(rms):
    a = _sine_record(fs=1000.0)
    with pytest.raises(ValueError) as info:
        rms(a, 1000.0)  # the rate [Hz], not the step: returned 6.8e-17 before
    message = str(info.value)
    assert "time step" in message and "sampling rate" in message
    assert "dt = 1/1000" in message


@pytest.mark.parametrize("rms", [weighted_rms, weighted_rms_fast])
@pytest.mark.parametrize("dt", [0.6, 1.0, 2.0, 50.0])
def test_weighted_rms_refuses_steps_too_coarse_for_wk(rms, dt):
    with pytest.raises(ValueError, match="dt"):
        rms(np.ones(64), dt)


@pytest.mark.parametrize("rms", [weighted_rms, weighted_rms_fast])
@pytest.mark.parametrize("dt", [0.0, -0.001, float("nan"), float("inf"), "0.001", True])
def test_weighted_rms_refuses_non_steps(rms, dt):
    with pytest.raises(ValueError, match="dt"):
        rms(np.ones(64), dt)


@pytest.mark.parametrize("rms", [weighted_rms, weighted_rms_fast])
def test_weighted_rms_still_accepts_the_largest_step(rms):
    # dt = MAX_DT (Nyquist 1 Hz) is the coarsest step still accepted; a numpy scalar works
    assert MAX_DT == 0.5
    assert np.isfinite(rms(np.ones(64), np.float64(MAX_DT)))


def test_weighted_rms_with_the_step_gives_the_wk_gain():
    # the right call on the same record: |W_k(5 Hz)| * amplitude / sqrt(2), ISO 2631-1 Table 3
    a = _sine_record(fs=1000.0, seconds=40.0)
    assert weighted_rms(a, 1.0 / 1000.0) == pytest.approx(1.039 * 2.0 / np.sqrt(2.0), rel=0.02)


def test_spectrogram_refuses_a_time_step_for_the_sampling_rate():
    x = _sine_record(fs=1000.0)
    with pytest.raises(ValueError, match="fs = 1/0.001"):
        spectrogram(x, 0.001)
    with pytest.raises(ValueError, match="time step"):
        wavelet_scalogram(x, 0.001)


# --- stability_chart takes axis strings ------------------------------------------------


def _same_chart(a, b):
    assert a.x == b.x and a.y == b.y and a.car == b.car and a.tau == b.tau
    assert np.array_equal(a.unstable_roots, b.unstable_roots)
    for name in ("crossing_omega", "crossing_theta", "crossing_direction", "delay_independent"):
        u, v = getattr(a, name), getattr(b, name)
        assert (u is None and v is None) or np.array_equal(u, v, equal_nan=True), name
    assert a.delay_independent_cr == b.delay_independent_cr
    assert a.spot_checks == b.spot_checks


def test_stability_chart_accepts_axis_strings():
    car = QuarterCar.paper(1300.0)
    with_strings = stability_chart("cr:500:3000:26", "tau:0:0.3:31", car, spot_checks=2)
    with_axes = stability_chart(
        parse_axis("cr:500:3000:26"), parse_axis("tau:0:0.3:31"), car, spot_checks=2
    )
    _same_chart(with_strings, with_axes)
    # and an Axis built by hand, the mixed case
    hand = Axis("cr", "adjustable_damping", 500.0, 3000.0, 26)
    _same_chart(stability_chart(hand, "tau:0:0.3:31", car, spot_checks=2), with_axes)


def test_stability_chart_strings_without_tau_axis():
    a = stability_chart("k2:15000:40000:9", "m2:250:450:7", QuarterCar.paper(1300.0), tau=0.02)
    b = stability_chart(
        parse_axis("k2:15000:40000:9"),
        parse_axis("m2:250:450:7"),
        QuarterCar.paper(1300.0),
        tau=0.02,
    )
    _same_chart(a, b)
    assert a.unstable_roots.shape == (7, 9)


def test_stability_chart_default_car_is_the_paper_car():
    a = stability_chart("cr:500:3000:6", "tau:0:0.3:5", spot_checks=0)
    assert a.car == QuarterCar.paper()


def test_stability_chart_rejects_bad_axes():
    with pytest.raises(ValueError, match="NAME:START:STOP:COUNT"):
        stability_chart("cr:500:3000", "tau:0:0.3:5")
    with pytest.raises(ValueError, match="unknown parameter"):
        stability_chart("speed:0:1:3", "tau:0:0.3:5")
    with pytest.raises(TypeError, match="x must be an Axis or a string"):
        stability_chart(500.0, "tau:0:0.3:5")
