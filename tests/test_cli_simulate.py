"""`delaysusp simulate` in-process: JSON, CSV, figure, roads, bad input."""

import csv
import json

import pytest

from delaysusp.cli import main


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_json_has_indices_and_divergence_fields(capsys):
    out = _json(capsys, ["simulate", "--cr", "1300", "--tau", "0.026", "--duration", "3", "--json"])
    for key in ("rms", "peak"):
        assert set(out[key]) >= {"body_acceleration", "suspension_travel", "tire_load"}
    assert out["diverged"] is False and out["diverged_at"] is None
    assert out["road"]["speed_m_s"] == pytest.approx(10 / 3.6)  # --speed default 10 km/h


def test_speed_in_kmh_and_bump_options(capsys):
    argv = ["simulate", "--speed", "36", "--bump-height", "0.1", "--bump-length", "0.5", "--json"]
    out = _json(capsys, [*argv, "--duration", "2"])
    assert out["road"] == {
        "kind": "bump", "height_m": 0.1, "length_m": 0.5, "speed_m_s": 10.0, "start_s": 0.25,
    }  # fmt: skip


def test_diverged_run_reports_time(capsys):
    argv = ["simulate", "--cr", "1300", "--tau", "0.03", "--duration", "60", "--json"]
    out = _json(capsys, [*argv, "--state-bound", "1"])
    assert out["diverged"] is True and 0 < out["diverged_at"] < 60


def test_csv_and_plot_several_delays(tmp_path, capsys):
    csv_path, png = tmp_path / "s.csv", tmp_path / "f.png"
    argv = ["simulate", "--cr", "1300", "--tau", "0.024,0.026", "--duration", "1.5"]
    assert main([*argv, "--out", str(csv_path), "--plot", str(png), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "0.024" in text and "0.026" in text
    with csv_path.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0][0] == "t_s"
    assert "body_acceleration_m_s2_tau0.024s" in rows[0]
    assert "tire_load_N_tau0.026s" in rows[0]
    assert len(rows) > 100 and float(rows[-1][0]) == pytest.approx(1.5)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_single_delay_csv_headers(tmp_path):
    path = tmp_path / "one.csv"
    assert main(["simulate", "--duration", "0.5", "--out", str(path)]) == 0
    header = path.read_text().splitlines()[0].split(",")
    assert header[:4] == ["t_s", "body_acceleration_m_s2", "suspension_travel_m", "tire_load_N"]


@pytest.mark.parametrize(
    "extra",
    [
        ["--road", "iso8608", "--iso-class", "d", "--seed", "4"],
        ["--road", "step", "--step-height", "0.02"],
        ["--road", "sine", "--frequency", "1.5"],
        ["--road", "sweep", "--f-end", "10"],
    ],
)
def test_other_roads(capsys, extra):
    out = _json(capsys, ["simulate", "--duration", "1", "--json", *extra])
    assert out["road"]["kind"] == extra[1]
    assert out["rms"]["tire_load"] > 0


def test_csv_profile_road(tmp_path, capsys):
    prof = tmp_path / "p.csv"
    prof.write_text("distance_m,height_m\n0,0\n1,0.01\n2,0\n3,-0.01\n4,0\n")
    out = _json(capsys, ["simulate", "--road", "csv", "--profile", str(prof), "--json"])
    assert out["road"]["kind"] == "csv" and out["rms"]["suspension_travel"] > 0


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--tau", "-0.1"], "--tau"),
        (["--tau", "0.1,abc"], "--tau"),
        (["--duration", "0"], "--duration"),
        (["--dt", "nan"], "--dt"),
        (["--road", "csv"], "--profile"),
        (["--road", "csv", "--profile", "/nonexistent/p.csv"], "cannot read"),
        (["--iso-class", "Z", "--road", "iso8608"], "iso-class"),
        (["--road", "sweep", "--start", "20", "--duration", "5"], "start"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, argv, message):
    assert main(["simulate", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_json_multi_delay_keeps_public_keys_and_weighted_comfort(capsys):
    from delaysusp.cli import main

    code = main(
        ["simulate", "--cr", "800", "--tau", "0,0.4", "--duration", "4", "--json", "--quiet"]
    )
    data = json.loads(capsys.readouterr().out)
    assert code == 0
    assert {"rms", "peak", "diverged", "diverged_at", "weighted_rms"} <= set(data)
    assert [r["tau_s"] for r in data["runs"]] == [0.0, 0.4]
    # W_k < 1.06 everywhere, so the weighted RMS stays below 1.06 x the plain RMS
    for r in data["runs"]:
        assert 0 < r["weighted_rms"]["body_acceleration"] < 1.06 * r["rms"]["body_acceleration"]


def test_unstable_delay_is_flagged_before_it_diverges(capsys):
    from delaysusp.cli import main

    code = main(["simulate", "--cr", "1300", "--tau", "0.025,0.026", "--duration", "5", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0
    assert [r["stable"] for r in data["runs"]] == [True, False]
    assert not any(r["diverged"] for r in data["runs"])
