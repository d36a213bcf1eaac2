"""`delaysusp timefreq` and `delaysusp response` in-process."""

import json

import numpy as np
import pytest

from delaysusp.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_low_band_dominates_near_the_critical_delay(capsys, tmp_path):
    """Paper, section 4 / Figs. 5-7: near the critical delay the 0-20 Hz band dominates
    and the signal energy grows with the delay."""
    fig, bands_fig = tmp_path / "tf.png", tmp_path / "bp.png"
    code, out, _ = run(
        capsys,
        "timefreq",
        "--cr",
        "1300",
        "--tau",
        "0.024,0.025,0.026",
        "--duration",
        "5",
        "--signal",
        "all",
        "--json",
        "--quiet",
        "--out",
        str(fig),
        "--band-plot",
        str(bands_fig),
    )
    assert code == 0
    data = json.loads(out)
    assert {"lo_hz", "hi_hz", "energy", "share"} <= set(data["bands"][0])
    assert data["bands"][0]["lo_hz"] == 0.0 and data["bands"][0]["hi_hz"] == 20.0
    energy = {}
    for item in data["results"]:
        # the anti-alias decimation to 200 Hz keeps the signal's energy
        assert item["energy_retained_by_decimation"] == pytest.approx(1.0, abs=0.01)
        shares = [b["share"] for b in item["bands"]]
        assert shares[0] > 0.95 and shares[0] > 20 * max(shares[1:]), item["signal"]
        assert sum(shares) == pytest.approx(1.0, rel=1e-9)
        energy[(item["signal"], item["tau"])] = item["total_energy"]
    for signal in ("body_acceleration", "suspension_travel", "tire_load"):
        e = [energy[(signal, tau)] for tau in (0.024, 0.025, 0.026)]
        assert e[0] < e[1] < e[2]
    assert fig.stat().st_size > 10_000 and bands_fig.stat().st_size > 10_000
    np.testing.assert_allclose(
        sorted(data["crossing_frequencies_hz"]),
        np.array([7.4156, 9.3384, 74.1631, 95.3802]) / (2 * np.pi),
        rtol=1e-4,
    )


def test_user_bands_and_wavelet(capsys):
    code, out, _ = run(
        capsys,
        "timefreq",
        "--cr",
        "800",
        "--tau",
        "0.4",
        "--duration",
        "4",
        "--bands",
        "0:5,5:20,20:100",
        "--method",
        "cwt",
        "--json",
        "--quiet",
    )
    assert code == 0
    data = json.loads(out)
    assert [(b["lo_hz"], b["hi_hz"]) for b in data["bands"]] == [(0, 5), (5, 20), (20, 100)]
    assert data["method"] == "cwt"


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["--bands", "20:10"], "band"),
        (["--bands", "0:20,10:30"], "bands 0:20 and 10:30 overlap"),
        (["--bands", "0:150"], "Nyquist"),
        (["--signal", "speed"], "--signal"),
        (["--method", "fft"], "--method"),
        (["--sample-rate", "0"], "--sample-rate"),
        (["--sample-rate", "5"], "fastest mode"),  # would drop the wheel-hop energy
        (["--sample-rate", "1e9"], "allowed"),
    ],
)
def test_timefreq_bad_input(capsys, argv, needle):
    code, out, err = run(capsys, "timefreq", "--duration", "1", "--quiet", *argv)
    assert code == 2 and out == "" and err.count("\n") == 1 and needle in err


def test_response_json_shape(capsys):
    code, out, _ = run(
        capsys, "response", "--cr", "1300", "--tau", "0.02", "--freq", "1,5,10", "--json"
    )
    assert code == 0
    data = json.loads(out)
    assert data["frequencies_hz"] == [1.0, 5.0, 10.0]
    for name in ("body_acceleration", "suspension_travel", "tire_load"):
        assert len(data[name]) == 3 and all(g > 0 for g in data[name])
    assert data["stable"] is True


def test_response_flags_unstable_delay(capsys, tmp_path):
    plot = tmp_path / "bode.png"
    code, out, _ = run(
        capsys,
        "response",
        "--cr",
        "1300",
        "--tau",
        "0.02,0.026",
        "--freq",
        "15",
        "--json",
        "--plot",
        str(plot),
    )
    data = json.loads(out)
    stable = [d["stable"] for d in data["per_delay"]]
    assert stable == [True, False]
    assert "warning" in data["per_delay"][1]
    assert data["per_delay"][1]["weighted_rms_body_acceleration_iso8608"] is None
    assert plot.stat().st_size > 10_000


@pytest.mark.parametrize("argv", [["--freq", "-1"], ["--freq", "x"], ["--tau", "nan"]])
def test_response_bad_input(capsys, argv):
    code, out, err = run(capsys, "response", *argv)
    assert code == 2 and out == "" and err.count("\n") == 1
