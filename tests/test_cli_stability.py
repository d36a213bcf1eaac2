"""`delaysusp stability` in-process through main(argv)."""

import json

import pytest

from delaysusp.cli import main

from ._independent import rhp_zero_count


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_has_the_public_keys(capsys):
    code, out, err = run(capsys, "stability", "--cr", "1300", "--tau-max", "0.5", "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    for key in (
        "tau0_stable",
        "delay_independent_cr",
        "delay_independent",
        "crossings",
        "critical_delay",
        "stable_delay_intervals",
    ):
        assert key in data
    assert data["tau0_stable"] is True and data["delay_independent"] is False
    assert data["delay_independent_cr"] == [[0.0, pytest.approx(1000.0)]]
    omegas = [c["omega"] for c in data["crossings"]]
    assert omegas == sorted(omegas, reverse=True)
    for c in data["crossings"]:
        assert set(c) >= {"omega", "theta", "direction", "delays"}
        assert c["direction"] in (1, -1)
        assert all(0 <= t <= 0.5 for t in c["delays"])
    assert 0.025 < data["critical_delay"] < 0.026
    assert len(data["stable_delay_intervals"]) == 4


def test_every_reported_window_is_stable_by_argument_principle(capsys):
    code, out, _ = run(capsys, "stability", "--cr", "1300", "--tau-max", "0.5", "--json")
    data = json.loads(out)
    from delaysusp.analysis.quasipoly import quasi_polynomial_from_dde
    from delaysusp.model.quarter_car import QuarterCar, quarter_car_dde

    qp = quasi_polynomial_from_dde(quarter_car_dde(QuarterCar(**data["model"])))
    for lo, hi in data["stable_delay_intervals"]:
        assert round(rhp_zero_count(qp.p, qp.q, 0.5 * (lo + hi))) == 0


def test_default_is_table_2_and_delay_independent(capsys):
    code, out, _ = run(capsys, "stability", "--json")
    data = json.loads(out)
    assert data["model"]["adjustable_damping"] == 800.0
    assert data["delay_independent"] is True and data["critical_delay"] is None
    assert data["crossings"] == []


def test_readable_table(capsys):
    code, out, _ = run(capsys, "stability", "--cr", "1300", "--tau-max", "0.5")
    assert code == 0
    assert "critical delay: 0.025670 s" in out
    assert "95.3802" in out and "stable delay intervals" in out


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["--sprung-mass", "0"], "--sprung-mass"),
        (["--sprung-mass", "-350"], "--sprung-mass"),
        (["--unsprung-mass", "abc"], "'abc'"),
        (["--tire-stiffness", "nan"], "nan"),
        (["--cr", "inf"], "inf"),
        (["--cr", "-1"], "--cr"),
        (["--tau-max", "0"], "--tau-max"),
        (["--tau-max", "-1"], "--tau-max"),
        (["--bogus"], "--bogus"),
        (["--config", "/nonexistent/x.toml"], "cannot read"),
    ],
)
def test_bad_input_gives_one_line_and_status_2(capsys, argv, needle):
    code, out, err = run(capsys, "stability", *argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and needle in err
    assert "Traceback" not in err


def test_unknown_command(capsys):
    code, _, err = run(capsys, "frobnicate")
    assert code == 2 and err.count("\n") == 1


def test_config_file_then_flags_override(tmp_path, capsys):
    cfg = tmp_path / "car.toml"
    cfg.write_text("[model]\ncr = 1300.0\nsprung_mass = 350\n[stability]\ntau_max = 0.1\n")
    code, out, _ = run(capsys, "stability", "--config", str(cfg), "--json")
    data = json.loads(out)
    assert data["model"]["adjustable_damping"] == 1300.0 and data["tau_max"] == 0.1
    code, out, _ = run(capsys, "stability", "--config", str(cfg), "--cr", "800", "--json")
    assert json.loads(out)["model"]["adjustable_damping"] == 800.0


@pytest.mark.parametrize(
    "text,needle",
    [
        ("[model\ncr = 1", "not valid TOML"),
        ("[model]\nwheel = 3\n", "unknown key 'wheel'"),
        ("[model]\nsprung_mass = -1\n", "sprung_mass"),
        ("[model]\ncr = 'x'\n", "[model] cr:"),  # the key as written, not adjustable_damping
        ("[stability]\ntau_max = 0\n", "tau_max"),
        ("[stability]\nfoo = 0\n", "unknown key 'foo'"),
        ("cr = 3\n", "[section]"),
    ],
)
def test_invalid_config(tmp_path, capsys, text, needle):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(text)
    code, out, err = run(capsys, "stability", "--config", str(cfg))
    assert code == 2 and out == "" and err.count("\n") == 1
    assert needle in err
