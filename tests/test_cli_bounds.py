"""Issue 11: every input the analysis commands accept ends in bounded memory and time,
with a correct result or one line of error (exit 2); never a verdict that contradicts
the exact crossing analysis.

The memory checks run the CLI in a subprocess under ``RLIMIT_AS`` = 2 GB and a
timeout: before the fix each of them grew to 12-14 GB or died with a MemoryError
traceback.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from delaysusp.cli import main

SRC = Path(__file__).resolve().parents[1] / "src"
LIMIT_BYTES = 2 * 1024**3

_PRELUDE = (
    "import resource, sys\n"
    f"resource.setrlimit(resource.RLIMIT_AS, ({LIMIT_BYTES}, {LIMIT_BYTES}))\n"
    "from delaysusp.cli import main\n"
    "sys.exit(main(sys.argv[1:]))\n"
)


def bounded(*argv: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    """``delaysusp ARGV`` in a subprocess limited to 2 GB of address space."""
    env = {**os.environ, "PYTHONPATH": str(SRC), "OPENBLAS_NUM_THREADS": "1"}
    return subprocess.run(
        [sys.executable, "-c", _PRELUDE, *argv],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
        check=False,
    )


def one_line_error(proc: subprocess.CompletedProcess) -> str:
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("delaysusp"), proc.stderr
    assert "Traceback" not in proc.stderr
    return lines[0]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# -- 1. the exact analysis: any tau_max ----------------------------------------------------


@pytest.mark.parametrize("tau_max", ["1e6", "1e9", "1e300"])
def test_stability_long_range_in_bounded_memory(tau_max):
    proc = bounded("stability", "--cr", "1300", "--tau-max", tau_max, "--json")
    assert proc.returncode == 0, proc.stderr[-500:]
    d = json.loads(proc.stdout)
    assert d["delays_truncated"] is True and d["stable_windows_complete"] is True
    assert len(d["stable_delay_intervals"]) == 4 and 0.025 < d["critical_delay"] < 0.026
    assert len(d["switches"]) <= d["switch_limit"]
    for c in d["crossings"]:  # the recorded keys, and the count of all delays
        assert {"omega", "theta", "direction", "delays", "delays_total"} <= set(c)


def test_stability_text_says_where_the_list_stops(capsys):
    code, out, err = run(capsys, "stability", "--cr", "1300", "--tau-max", "1e9")
    assert code == 0 and err == ""
    assert "listed up to 0.42324 s, after which at least one root stays" in out
    assert "about 2.965e+10 stability switches" in out
    assert "> tau_max" not in out  # every crossing's first delay is within 1e9 s


@pytest.mark.parametrize(
    "argv",
    [
        ["response", "--cr", "1300", "--tau", "1e9", "--freq", "1"],
        ["control", "--tau-max", "1e9", "--no-simulate"],
        ["control", "--law", "groundhook", "--tau", "1e6", "--tau-max", "1e9", "--no-simulate"],
    ],
)
def test_commands_on_the_exact_analysis_in_bounded_memory(argv):
    proc = bounded(*argv)
    assert proc.returncode == 0, proc.stderr[-500:]
    assert "Traceback" not in proc.stderr


def test_response_at_a_long_delay_is_unstable(capsys):
    code, out, _ = run(capsys, "response", "--cr", "1300", "--tau", "1e9", "--freq", "1")
    assert code == 0 and "UNSTABLE: not a steady state" in out


def test_control_gain_out_of_range_is_one_line():
    line = one_line_error(bounded("control", "--law", "skyhook", "--gain", "1e12"))
    assert "--gain must be in [0, 1e+07] N*s/m, got 1e+12" in line


# -- 2. roots: never a verdict the exact analysis contradicts ------------------------------


@pytest.mark.parametrize(
    ("tau", "count"), [("100", "738"), ("1000", "7366"), ("1e9", "about"), ("1.7e308", "about")]
)
def test_roots_beyond_reach_refused_with_the_exact_verdict(tau, count):
    line = one_line_error(bounded("roots", "--cr", "1300", "--tau", tau, timeout=60))
    assert "more than the limit of 320: not computed" in line
    assert f"exact crossing analysis: unstable, {count}" in line
    assert "resolved for --tau up to 5.17 s" in line
    assert "asymptotically stable" not in line


@pytest.mark.parametrize("tau", ["0.3", "1", "5"])
def test_roots_at_long_delays_print_the_exact_verdict(capsys, tau):
    code, out, err = run(capsys, "roots", "--cr", "1300", "--tau", tau)
    assert code == 0, err
    assert out.rstrip().endswith("unstable")


def test_roots_that_contradict_the_exact_count_are_an_error(capsys, monkeypatch):
    """If the spectral roots disagree with the crossings, say so and exit 2 (no table)."""
    from delaysusp.analysis.roots import CharacteristicRoots

    monkeypatch.setattr(CharacteristicRoots, "consistent_with", lambda self, n: False)
    code, out, err = run(capsys, "roots", "--cr", "1300", "--tau", "0.026")
    assert code == 2 and out == ""
    assert "not resolved" in err and "exact crossing analysis unstable, 2 roots" in err


def test_locus_beyond_reach_is_refused_at_once():
    proc = bounded("roots", "--cr", "1300", "--locus", "tau:0:100:50", "--quiet", timeout=30)
    line = one_line_error(proc)
    assert "delays up to 5.17 s can be resolved" in line


def test_locus_with_too_much_work_is_refused(capsys):
    code, out, err = run(capsys, "roots", "--cr", "1300", "--locus", "tau:0:5:1000", "--quiet")
    assert code == 2 and "use at most about" in err and len(err.strip().splitlines()) == 1


# -- 3. chart: a failed self-check is an error; the grid's size is checked first -----------


def test_chart_too_many_cells_refused_before_allocating():
    proc = bounded("chart", "--x", "cr:1:2:100000", "--y", "tau:0:1:100000", timeout=30)
    line = one_line_error(proc)
    assert "10000000000 cells is more than the limit of 4000000 cells; use fewer points" in line


def test_chart_failed_spot_check_is_an_error(capsys, monkeypatch, tmp_path):
    import delaysusp.analysis.chart as chart

    monkeypatch.setattr(chart, "spectral_unstable_count", lambda dde, tau: 99)
    out_csv = tmp_path / "c.csv"
    code, out, err = run(
        capsys,
        *("chart", "--x", "cr:500:3000:6", "--y", "tau:0:0.3:5", "--csv", str(out_csv), "--quiet"),
    )
    assert code == 2 and out == "" and not out_csv.exists()
    assert "error: spectral spot check failed at cr = " in err
    assert "spectral method 99 roots" in err and len(err.strip().splitlines()) == 1


def test_chart_cells_beyond_the_spectral_reach_are_not_compared(capsys):
    """A 1 g wheel under 3000 N*s/m: crossings near 3e6 rad/s, hundreds of thousands of
    unstable roots (right); the spectral method cannot resolve those cells and says so."""
    code, out, err = run(
        capsys, "chart", "--x", "cr:500:3000:6", "--y", "tau:0:0.3:5", "--unsprung-mass", "1e-3"
    )
    assert code == 0, err
    assert "beyond the spectral method's reach, not checked" in out


def test_chart_spot_checks_are_bounded(capsys):
    code, _, err = run(
        capsys, "chart", *("--x", "cr:500:3000:6", "--y", "tau:0:0.3:5"), "--spot-checks", "1000000"
    )
    assert code == 2 and "--spot-checks must be in [0, 100]" in err


def test_chart_delays_beyond_exact_integer_counts_refused(capsys):
    code, _, err = run(capsys, "chart", "--x", "cr:500:3000:6", "--y", "tau:0:1e300:5")
    assert code == 2 and "a chart counts roots up to" in err


def test_chart_axis_beyond_the_parameter_range_refused(capsys):
    code, _, err = run(capsys, "chart", "--x", "cr:500:1e300:6", "--y", "tau:0:0.3:5")
    assert code == 2
    assert "adjustable_damping must be in [0, 1e+07] N*s/m, got 1e+300" in err


def test_chart_help_lists_the_axis_names(capsys):
    with pytest.raises(SystemExit):
        main(["chart", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    for name in ("tau (delay) [s]", "sprung_mass (m2) [kg]", "adjustable_damping (cr/c_r)"):
        assert name in out
    assert "at most 4000000 cells" in out


# -- 4. extreme model values: a range, stated ----------------------------------------------


@pytest.mark.parametrize("command", ["stability", "roots", "response", "simulate", "chart"])
@pytest.mark.parametrize(
    ("flag", "value", "message"),
    [
        ("--sprung-mass", "1e308", "--sprung-mass must be in [0.001, 1e+07] kg, got 1e+308"),
        ("--unsprung-mass", "1e-300", "--unsprung-mass must be in [0.001, 1e+07] kg, got 1e-300"),
        ("--cr", "1e300", "--cr must be in [0, 1e+07] N*s/m, got 1e+300"),
    ],
)
def test_extreme_model_values_are_one_line_with_the_range(capsys, command, flag, value, message):
    extra = {
        "chart": ["--x", "cr:500:3000:6", "--y", "tau:0:0.3:5"],
        "simulate": ["--duration", "1"],
    }
    code, out, err = run(capsys, command, flag, value, *extra.get(command, []))
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and message in err


# -- 5. control --plot / --csv without a chart ---------------------------------------------


@pytest.mark.parametrize("flag", ["--plot", "--csv"])
def test_control_output_without_a_chart_is_an_error(capsys, tmp_path, flag):
    target = tmp_path / ("f.png" if flag == "--plot" else "f.csv")
    code, out, err = run(capsys, "control", "--no-simulate", flag, str(target))
    assert code == 2 and out == "" and not target.exists()
    assert "give --chart-gain and --chart-tau" in err


def test_control_chart_limits(capsys):
    code, _, err = run(
        capsys,
        *("control", "--law", "skyhook", "--chart-gain", "gain:0:3000:30000"),
        *("--chart-tau", "tau:0:0.2:2000"),
    )
    assert code == 2 and "more than the limit of 4000000 cells" in err
    code, _, err = run(
        capsys,
        *("control", "--law", "skyhook", "--chart-gain", "gain:0:1e12:3"),
        *("--chart-tau", "tau:0:0.2:3"),
    )
    assert code == 2 and "gain must be in [0, 1e+07] N*s/m, got 1e+12" in err


# -- the exact analysis's own consistency check is an error, not a traceback --------------


@pytest.mark.parametrize(
    ("module", "name", "argv"),
    [
        ("stability_cmd", "quarter_car_stability", ["stability"]),
        ("roots_cmd", "quarter_car_stability", ["roots", "--tau", "0.02"]),
        ("response_cmd", "quarter_car_stability", ["response", "--freq", "1"]),
        ("control_cmd", "law_stability", ["control", "--law", "skyhook", "--no-simulate"]),
    ],
)
def test_inconsistent_crossings_are_one_line(capsys, monkeypatch, module, name, argv):
    import importlib

    from delaysusp.analysis.stability import InconsistentCrossings

    def fail(*args, **kwargs):
        raise InconsistentCrossings("inconsistent crossing count at tau=0.1 s; please report")

    monkeypatch.setattr(importlib.import_module(f"delaysusp.cli.{module}"), name, fail)
    code, out, err = run(capsys, *argv, "--quiet") if argv[0] == "control" else run(capsys, *argv)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "inconsistent crossing count" in err
