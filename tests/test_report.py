"""`delaysusp reproduce`: report content, files, JSON, paper-vs-computed rows, replacement."""

from __future__ import annotations

import csv
import json
import math
import re

import pytest

from delaysusp.cli import main
from delaysusp.report import (
    PAPER_TABLE3,
    PAPER_TABLE4,
    PAPER_TABLE4_GROWTH,
    compare_with_paper,
    paper_claims,
)
from delaysusp.report_html import MARKER, NotAReportError, write_report

from ._report_fixture import reproduced  # noqa: F401  (session fixture)

FIGURES = (
    "fig3_time_series_cr800.png",
    "fig4_time_series_cr1300.png",
    "fig5_spectrogram_body_acceleration.png",
    "fig6_spectrogram_suspension_travel.png",
    "fig7_spectrogram_tire_load.png",
    "root_locus_cr1300.png",
    "stability_chart.png",
    "frequency_response_cr800.png",
    "frequency_response_cr1300.png",
)


def test_files_exist_and_json_is_valid(reproduced):  # noqa: F811
    out, _, _ = reproduced
    for name in ("report.html", "report.md", "results.json", MARKER, *FIGURES):
        assert (out / name).is_file(), name
    for png in FIGURES:
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert data["generator"] == "delaysusp reproduce"
    assert sorted(data["files"]) == sorted(p.name for p in out.iterdir() if p.name != MARKER)
    s = data["study"]["stability"]
    assert s["cr=800"]["delay_independent"] is True
    assert s["cr=1300"]["critical_delay"] == pytest.approx(0.025670, abs=1e-6)
    assert len(s["cr=1300"]["stable_delay_intervals"]) == 4


def test_every_csv_has_header_and_rows(reproduced):  # noqa: F811
    out, _, _ = reproduced
    csvs = sorted(out.glob("*.csv"))
    assert {p.stem for p in csvs} >= {"table3", "table4", "crossings", "paper_vs_computed"}
    for p in csvs:
        rows = list(csv.reader(p.open(encoding="utf-8")))
        assert len(rows) >= 2 and all(len(r) == len(rows[0]) for r in rows), p.name


def test_stdout_summary_names_the_report(reproduced):  # noqa: F811
    out, stdout, _ = reproduced
    assert str(out / "report.html") in stdout
    assert "critical delay 0.025670 s" in stdout
    assert "0.051707 .. 0.091545" in stdout


def test_every_printed_number_is_in_the_comparison(reproduced):  # noqa: F811
    out, _, _ = reproduced
    rows = json.loads((out / "results.json").read_text(encoding="utf-8"))["paper_vs_computed"]
    printed = {r["paper"] for r in rows}
    for table in (PAPER_TABLE3, PAPER_TABLE4, PAPER_TABLE4_GROWTH):
        for cells in table.values():
            assert set(cells) <= printed
    assert {"7.4156", "9.3384", "74.1631", "95.38042", "-0.7192", "0.025"} <= printed
    for r in rows:
        assert r["status"] in ("agrees", "close", "differs", "not printed")
        if r["status"] != "agrees":
            assert r["reason"], r["quantity"]
        assert r["proof"], r["quantity"]
    cos = [r for r in rows if r["quantity"].startswith("cos θ")]
    assert len(cos) == 4 and all("misprint" in r["reason"] for r in cos)
    assert all(r["ours"] == pytest.approx(-1000 / 1300) for r in cos)


def test_numbers_appear_in_html_and_markdown(reproduced):  # noqa: F811
    out, _, _ = reproduced
    page = (out / "report.html").read_text(encoding="utf-8")
    md = (out / "report.md").read_text(encoding="utf-8")
    for text in (page, md):
        for needle in ("95.3802", "-0.76923", "0.025670", "0.051707", "0.223296", "[0, 1000)"):
            assert needle in text, needle
        for cells in PAPER_TABLE3.values():
            assert all(c in text for c in cells)
    # offline: no remote resource, images are relative files that exist
    assert not re.search(r"(src|href)=['\"]https?:", page)
    for src in re.findall(r"<img src='([^']+)'", page):
        assert (out / src).is_file()
    for src in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md):
        assert (out / src).is_file()


def test_reasons_and_claims(tmp_path):
    from delaysusp.report import run_study

    study = run_study()
    rows = compare_with_paper(study)
    crit = next(r for r in rows if r.quantity.startswith("critical delay"))
    assert crit.paper == "0.025" and crit.ours == pytest.approx(0.02567025, abs=1e-7)
    assert "rounding" in crit.reason
    assert study.critical_checks["spectral_unstable_roots_before"] == 0
    assert study.critical_checks["spectral_unstable_roots_after"] == 2
    for checks in study.segment_checks.values():
        assert all(c.agree for c in checks)
    for c in study.crossing_checks[1300.0]:
        assert abs(c.root.real) < 1e-6 and c.root.imag == pytest.approx(c.omega, rel=1e-8)
    # Table cells within 2 % (bump fitted), growth ratios within 6 %
    for r in rows:
        if r.quantity.startswith("Table") and "growth" not in r.quantity:
            assert abs(r.rel_diff) < 0.02, r.quantity
        if "growth" in r.quantity:
            assert abs(r.rel_diff) < 0.06, r.quantity
    assert all(c.holds for c in paper_claims(study))
    assert math.isclose(sum(study.band_powers[("tire_load", 0.026)].share), 1.0, rel_tol=1e-9)

    # --- replacement and interruption, with this study (no second computation) ---
    out = tmp_path / "rep"
    write_report(study, out)
    (out / "stale.txt").write_text("from an older run")
    before = (out / "report.html").read_bytes()
    write_report(study, out)
    assert not (out / "stale.txt").exists()  # replaced whole
    assert (out / "report.html").read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]  # no temp dirs left

    calls = []

    def interrupt(label):
        calls.append(label)
        if len(calls) == 3:
            raise KeyboardInterrupt

    (out / "stale.txt").write_text("kept: the old report must survive")
    with pytest.raises(KeyboardInterrupt):
        write_report(study, out, on_step=interrupt)
    assert (out / "stale.txt").is_file() and (out / "report.html").read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]

    fresh = tmp_path / "new"
    calls.clear()
    with pytest.raises(KeyboardInterrupt):
        write_report(study, fresh, on_step=interrupt)
    assert not fresh.exists()  # nothing that looks like a report
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_refuses_to_replace_a_directory_that_is_not_a_report(tmp_path, capsys):
    victim = tmp_path / "home"
    victim.mkdir()
    (victim / "thesis.tex").write_text("precious")
    assert main(["reproduce", "--out", str(victim), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "not a delaysusp report" in err and err.count("\n") == 1
    assert (victim / "thesis.tex").read_text() == "precious"
    with pytest.raises(NotAReportError):
        write_report(None, victim)  # checked before anything is computed or written
