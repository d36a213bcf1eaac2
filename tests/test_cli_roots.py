"""`delaysusp roots` and `delaysusp chart` in-process."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from delaysusp.analysis.quasipoly import quarter_car_quasi_polynomial
from delaysusp.cli import main
from delaysusp.model.quarter_car import PAPER_TABLE2


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_roots_json_paper_case(capsys):
    code, out, err = run(capsys, "roots", "--cr", "1300", "--tau", "0.026", "--json")
    assert code == 0
    d = json.loads(out)
    roots = d["roots"]
    assert all(set(r) == {"re", "im"} for r in roots)
    assert all(r["im"] >= 0 for r in roots)
    assert [r["re"] for r in roots] == sorted((r["re"] for r in roots), reverse=True)
    top = complex(roots[0]["re"], roots[0]["im"])
    assert 0 < top.real < 1 and 90 < top.imag < 100
    assert d["spectral_abscissa"] == roots[0]["re"]
    assert max(d["residuals"]) < 1e-14
    qp = quarter_car_quasi_polynomial(PAPER_TABLE2.with_adjustable_damping(1300))
    assert abs(qp(top, 0.026)) < 1e-13 * (abs(qp.P(top)) + abs(qp.Q(top)))


def test_roots_table_and_count(capsys):
    code, out, _ = run(capsys, "roots", "--cr", "1300", "--tau", "0.024", "--count", "3")
    assert code == 0
    assert "damping" in out and "f [Hz]" in out and "asymptotically stable" in out
    assert len([ln for ln in out.splitlines() if ln.strip().startswith(("+", "-"))]) == 3


def test_roots_locus_outputs(capsys, tmp_path):
    png, csvp = tmp_path / "l.png", tmp_path / "l.csv"
    code, out, err = run(
        capsys,
        "roots",
        "--cr",
        "1300",
        "--locus",
        "tau:0:0.1:41",
        "--count",
        "2",
        "--out",
        str(png),
        "--csv",
        str(csvp),
        "--json",
        "--quiet",
    )
    assert code == 0 and err == ""
    d = json.loads(out)
    assert png.stat().st_size > 5000
    rows = list(csv.reader(csvp.open()))
    assert rows[0][:2] == ["tau_s", "spectral_abscissa_1_s"] and len(rows) == 42
    changes = np.array(d["sign_changes"])
    assert np.min(np.abs(changes - 0.025670)) < 0.1 / 40


def test_chart_cli_writes_png_and_csv(capsys, tmp_path):
    png, csvp = tmp_path / "chart.png", tmp_path / "chart.csv"
    code, out, err = run(
        capsys,
        "chart",
        "--x",
        "cr:500:3000:26",
        "--y",
        "tau:0:0.3:31",
        "--out",
        str(png),
        "--csv",
        str(csvp),
        "--quiet",
    )
    assert code == 0 and err == ""
    assert png.stat().st_size > 10_000
    rows = list(csv.reader(csvp.open()))
    assert rows[0] == ["cr", "tau", "unstable_roots"]
    assert len(rows) == 1 + 26 * 31


@pytest.mark.parametrize(
    "argv",
    [
        ["chart", "--x", "cr:500:3000", "--y", "tau:0:0.3:31"],
        ["chart", "--x", "speed:0:1:3", "--y", "tau:0:0.3:31"],
        ["chart", "--x", "cr:500:3000:-4", "--y", "tau:0:0.3:31"],
        ["chart", "--x", "cr:500:3000:4", "--y", "k2:1e4:2e4:3"],
        ["chart", "--x", "cr:500:3000:4"],
        ["roots", "--tau", "-1"],
        ["roots", "--count", "0"],
        ["roots", "--locus", "cr:0:1:3"],
        ["roots", "--csv", "x.csv"],
    ],
)
def test_bad_input_is_one_line_and_exit_2(capsys, argv):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and "error" in err
