"""The notebook API of issue 10 item 5: constructors, unit-named keywords, guarded
arguments, short reprs and ``.plot()`` methods of the model, analysis and signals layers."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from delaysusp.analysis.chart import stability_chart
from delaysusp.analysis.locus import root_locus
from delaysusp.analysis.quasipoly import (
    QuasiPolynomial,
    quarter_car_quasi_polynomial,
    quasi_polynomial_from_dde,
)
from delaysusp.analysis.response import quarter_car_frequency_response
from delaysusp.analysis.roots import characteristic_roots
from delaysusp.analysis.routh import routh_table
from delaysusp.analysis.stability import analyze_delay_stability, quarter_car_stability
from delaysusp.model.axes import Axis, parse_axis
from delaysusp.model.quarter_car import PAPER_TABLE2, QuarterCar, quarter_car_dde
from delaysusp.model.roads import ISO8608Road, ProfileRoad, SpeedBump
from delaysusp.signals.comfort import MAX_DT, weighted_rms, weighted_rms_fast
from delaysusp.signals.timefreq import band_power, default_bands, spectrogram, wavelet_scalogram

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


# --- short reprs ---------------------------------------------------------------------

CAR_1300 = QuarterCar(**TABLE2, adjustable_damping=1300.0)


def _short(text: str, limit: int = 220) -> str:
    assert "\n" not in text and len(text) <= limit, text
    assert "array(" not in text and "np.float" not in text, text
    return text


@pytest.fixture(scope="module")
def analysis_1300():
    return quarter_car_stability(CAR_1300, 0.5)


def test_stability_analysis_repr(analysis_1300):
    text = _short(repr(analysis_1300))
    # critical delay from the analysis itself, printed to 6 decimals (paper: 0.0257 s)
    assert text == (
        "StabilityAnalysis(c_r=1300 N*s/m, stable at tau=0, critical delay "
        f"{analysis_1300.critical_delay:.6f} s, "
        f"{len(analysis_1300.stable_delay_intervals)} stable windows up to 0.5 s)"
    )
    assert "critical delay 0.0256" in text or "critical delay 0.0257" in text


def test_stability_analysis_repr_of_the_delay_independent_car():
    text = _short(repr(quarter_car_stability(QuarterCar.paper(800.0), 1.2)))
    assert "c_r=800 N*s/m" in text and "stable for every delay" in text
    assert "1 stable window up to 1.2 s" in text


def test_stability_analysis_repr_without_a_gain():
    qp = quasi_polynomial_from_dde(quarter_car_dde(CAR_1300))
    text = _short(repr(analyze_delay_stability(qp, 0.5)))
    assert text.startswith("StabilityAnalysis(stable at tau=0, critical delay")


def test_stability_analysis_repr_unstable_at_zero_delay():
    # s^2 - s + 1 + 0.1 s e^{-s tau}: two roots in the right half plane at tau = 0
    text = _short(repr(analyze_delay_stability(QuasiPolynomial([1.0, -1.0, 1.0], [0.0, 0.1]), 1.0)))
    assert "unstable at tau=0 (2 roots with Re s > 0)" in text


def test_crossing_repr(analysis_1300):
    first = analysis_1300.crossings[0]
    text = _short(repr(first))
    assert text.startswith(f"Crossing(omega={first.omega:.6g} rad/s")
    assert "destabilising" in text and f"{len(first.delays)} delays" in text
    assert all(_short(repr(c)) for c in analysis_1300.crossings)


def test_characteristic_roots_repr():
    r = characteristic_roots(quarter_car_dde(CAR_1300), 0.026, 5)
    text = _short(repr(r))
    top = r.roots[0]
    assert top.real > 0  # just past the critical delay 0.02567 s
    assert text.startswith("CharacteristicRoots(tau=0.026 s, 5 roots, rightmost +0.188")
    assert f"±{top.imag:.5g}i 1/s" in text and "unstable" in text
    stable = _short(repr(characteristic_roots(quarter_car_dde(CAR_1300), 0.02, 5)))
    assert stable.endswith(", stable)")


def test_root_locus_repr():
    locus = root_locus(quarter_car_dde(CAR_1300), np.linspace(0.0, 0.05, 11), count=3)
    text = _short(repr(locus))
    assert text.startswith("RootLocus(11 delays 0..0.05 s, 3 branches, spectral abscissa")
    # the first sign change is the critical delay, within the grid spacing 0.005 s
    assert abs(locus.sign_changes()[0] - 0.02567) < 0.005
    assert "crosses 0 near tau = 0.02" in text


def test_stability_chart_repr():
    chart = stability_chart("cr:500:3000:26", "tau:0:0.3:31", CAR_1300, spot_checks=3)
    text = _short(repr(chart))
    stable = int(np.sum(chart.unstable_roots == 0))
    assert text.startswith(f"StabilityChart(cr 26 x tau 31, {stable}/806 cells stable")
    assert "spot checks 3/3 agree" in text


def test_frequency_response_repr():
    fr = quarter_car_frequency_response(CAR_1300, 0.02, [1.0, 5.0, 10.0, 15.0])
    text = _short(repr(fr))
    assert text == (
        "FrequencyResponse(tau=0.02 s, 4 frequencies 1..15 Hz, "
        "outputs body_acceleration, suspension_travel, tire_load; stable)"
    )
    late = _short(repr(quarter_car_frequency_response(CAR_1300, 0.03, [1.0, 15.0])))
    assert "unstable" in late


def test_spectrogram_and_band_power_repr():
    fs = 1000.0
    t = np.arange(0.0, 4.0, 1.0 / fs)
    spec = spectrogram(np.sin(2 * np.pi * 5.0 * t), fs)
    text = _short(repr(spec))
    assert text.startswith(f"Spectrogram(stft hann, {spec.frequencies.size} bins 0..500 Hz")
    bp = band_power(spec, [(0.0, 20.0), (20.0, 500.0)])
    text = _short(repr(bp))
    assert bp.share[0] > 0.99  # a 5 Hz tone
    assert (
        text
        == f"BandPower(0-20 Hz {100 * bp.share[0]:.1f} %, 20-500 Hz {100 * bp.share[1]:.1f} %; {spec.times.size} slices)"
    )
    many = _short(repr(band_power(spec, default_bands(500.0))))
    assert "(25 bands)" in many


def test_routh_and_quasi_polynomial_repr():
    qp = quarter_car_quasi_polynomial(CAR_1300)
    text = _short(repr(qp))
    assert text.startswith("QuasiPolynomial(p=[6.858e+09, 2.54e+08,")  # k1 k2, k1 c2
    assert _short(repr(routh_table(qp.at_zero_delay()))) == (
        "RouthTable(degree 4, sign changes 0, stable)"
    )
    assert "unstable, 2 roots with Re s > 0" in repr(routh_table([1.0, -1.0, 1.0]))


# --- .plot() returns the figure --------------------------------------------------------


@pytest.fixture
def agg():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")  # the test selects the backend; the library never does
    import matplotlib.pyplot as plt

    yield plt
    plt.close("all")


def test_stability_chart_plot(agg):
    from matplotlib.collections import QuadMesh
    from matplotlib.figure import Figure

    chart = stability_chart("cr:500:3000:11", "tau:0:0.3:13", CAR_1300, spot_checks=0)
    fig = chart.plot()
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    mesh = next(c for c in ax.collections if isinstance(c, QuadMesh))
    assert np.array_equal(np.asarray(mesh.get_array()).reshape(13, 11), chart.unstable_roots)
    assert ax.get_xlabel() == chart.x.label and ax.get_ylabel() == chart.y.label
    # on a given Axes, without the crossing curves
    fig2, ax2 = agg.subplots()
    assert chart.plot(ax=ax2, curves=False) is fig2
    assert not ax2.get_lines()


def test_root_locus_plot(agg):
    from matplotlib.figure import Figure

    locus = root_locus(quarter_car_dde(CAR_1300), np.linspace(0.0, 0.06, 7), count=2)
    fig = locus.plot()
    assert isinstance(fig, Figure)
    line = fig.axes[0].get_lines()[0]
    assert np.array_equal(line.get_xdata(), locus.taus)
    assert np.array_equal(line.get_ydata(), locus.spectral_abscissa)
    # with the analysis: its crossing delays in range are drawn as vertical lines
    analysis = quarter_car_stability(CAR_1300, 0.06)
    fig2, ax2 = agg.subplots()
    assert locus.plot(ax=ax2, analysis=analysis) is fig2
    switches = [sw.tau for sw in analysis.switches if sw.tau <= 0.06]
    assert len(ax2.get_lines()) == 2 + len(switches)  # curve, zero line, one per switch


def test_characteristic_roots_plot(agg):
    from matplotlib.figure import Figure

    r = characteristic_roots(quarter_car_dde(CAR_1300), 0.026, 4)
    fig = r.plot()
    assert isinstance(fig, Figure)
    xs = np.concatenate(
        [ln.get_xdata() for ln in fig.axes[0].get_lines() if ln.get_marker() == "o"]
    )
    ys = np.concatenate(
        [ln.get_ydata() for ln in fig.axes[0].get_lines() if ln.get_marker() == "o"]
    )
    # each root and its conjugate
    assert_allclose(np.sort(xs), np.sort(np.concatenate([r.roots.real, r.roots.real])))
    assert_allclose(np.sort(ys), np.sort(np.concatenate([r.roots.imag, -r.roots.imag])))


def test_frequency_response_plot(agg):
    from matplotlib.figure import Figure

    f = np.geomspace(0.5, 50.0, 60)
    fr = quarter_car_frequency_response(CAR_1300, 0.02, f)
    fig = fr.plot()
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    for ax, name in zip(fig.axes, fr.responses, strict=True):
        assert_allclose(ax.get_lines()[0].get_ydata(), fr.gain(name))
    fig2, ax2 = agg.subplots()
    assert fr.plot(ax=ax2, outputs=["tire_load"]) is fig2
    assert_allclose(ax2.get_lines()[0].get_ydata(), fr.gain("tire_load"))
    with pytest.raises(ValueError, match="one Axes per output"):
        fr.plot(ax=ax2)  # three outputs, one Axes


def test_spectrogram_and_band_power_plot(agg):
    from matplotlib.collections import QuadMesh
    from matplotlib.figure import Figure

    fs = 500.0
    t = np.arange(0.0, 6.0, 1.0 / fs)
    spec = spectrogram(np.sin(2 * np.pi * 12.0 * t), fs)
    fig = spec.plot(signal="body_acceleration", fmax=50.0, crossings_hz=[15.0])
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    mesh = next(c for c in ax.collections if isinstance(c, QuadMesh))
    keep = spec.frequencies <= 50.0
    shown = np.asarray(mesh.get_array()).reshape(keep.sum(), -1)
    assert_allclose(shown, spec.psd_db()[keep][:, spec.interior])
    assert "body acceleration" in ax.get_title().lower()
    bp = band_power(spec, [(0.0, 20.0), (20.0, 250.0)])
    fig = bp.plot(signal="body_acceleration")
    assert isinstance(fig, Figure) and len(fig.axes[0].get_lines()) == 2


def test_plot_functions_keep_their_old_calls(agg):
    # report/ and cli/ call these without the new keywords
    from delaysusp.plotting.timefreq import plot_frequency_response, plot_spectrograms

    fs = 500.0
    t = np.arange(0.0, 4.0, 1.0 / fs)
    spec = spectrogram(np.sin(2 * np.pi * 12.0 * t), fs)
    fig, axes = plot_spectrograms({("body_acceleration", 0.02): spec}, fmax=40.0)
    assert axes.shape == (1, 1)
    fr = quarter_car_frequency_response(CAR_1300, 0.02, [1.0, 2.0, 5.0])
    fig, axes = plot_frequency_response([fr, fr], crossings_hz=[1.5])
    assert axes.shape == (3, 1) and len(axes[0, 0].get_lines()) >= 2


# --- the computing core stays a library ------------------------------------------------

CORE_MODULES = [
    "delaysusp.model.quarter_car",
    "delaysusp.model.dde",
    "delaysusp.model.roads",
    "delaysusp.analysis.quasipoly",
    "delaysusp.analysis.routh",
    "delaysusp.analysis.realroots",
    "delaysusp.analysis.stability",
    "delaysusp.analysis.roots",
    "delaysusp.analysis.locus",
    "delaysusp.analysis.chart",
    "delaysusp.analysis.response",
    "delaysusp.signals.comfort",
    "delaysusp.signals.timefreq",
    "delaysusp.signals.indices",
]
#: Nothing of these may be loaded by the model, analysis and signals layers.
FORBIDDEN = ("matplotlib", "tqdm", "delaysusp.cli", "delaysusp.plotting", "delaysusp.report")


def _modules_after_import(*modules: str) -> list[str]:
    """``sys.modules`` of a fresh interpreter after importing ``modules``."""
    code = f"import sys, {', '.join(modules)}; print('\\n'.join(sorted(sys.modules)))"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=_env()
    ).stdout
    return out.split()


def _forbidden(loaded: list[str]) -> list[str]:
    return [m for m in loaded if any(m == f or m.startswith(f + ".") for f in FORBIDDEN)]


def _env():
    import delaysusp

    env = dict(os.environ)
    src = str(Path(delaysusp.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join([src, env.get("PYTHONPATH", "")])
    return env


def test_core_modules_import_no_plotting_progress_or_cli():
    loaded = _modules_after_import(*CORE_MODULES)  # one interpreter for all (fast path)
    assert set(CORE_MODULES) <= set(loaded)  # the imports did happen
    if _forbidden(loaded):  # name the culprits, one fresh interpreter each
        culprits = {m: _forbidden(_modules_after_import(m)) for m in CORE_MODULES}
        pytest.fail(f"core modules import { ({m: b for m, b in culprits.items() if b}) }")


def test_the_import_check_can_fail():
    assert "matplotlib" in _forbidden(_modules_after_import("delaysusp.plotting.chart"))


def test_plot_keeps_the_users_matplotlib_backend():
    code = (
        "import matplotlib; matplotlib.use('svg')\n"
        "from delaysusp.analysis.chart import stability_chart\n"
        "stability_chart('cr:500:3000:3', 'tau:0:0.3:3', spot_checks=0).plot()\n"
        "print(matplotlib.get_backend())"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=_env()
    ).stdout
    assert out.strip().lower() == "svg"
