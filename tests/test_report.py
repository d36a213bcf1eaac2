"""`delaysusp reproduce`: report content, files, JSON, paper-vs-computed rows, replacement."""

from __future__ import annotations

import csv
import json
import math
import re
import time
from pathlib import Path

import numpy as np
import pytest

from delaysusp.cli import main
from delaysusp.report.directory import ForeignFilesError, write_marker
from delaysusp.report.writer import MARKER, NotAReportError, write_report
from delaysusp.studies.paper import (
    PAPER_TABLE3,
    PAPER_TABLE4,
    PAPER_TABLE4_GROWTH,
    compare_with_paper,
    paper_claims,
)

# one worker runs every test of the paper study, so it is computed once (conftest.py)
pytestmark = pytest.mark.xdist_group("paper_study")

#: Verbatim excerpt of the paper's text holding Tables 3 and 4 (source named in its header).
PAPER_EXCERPT = Path(__file__).parent / "data" / "paper" / "tables-3-4.txt"

# The paper's printed strings, copied from its Tables 3 and 4 (Wang, Luo & Zhang 2023,
# PAPER_EXCERPT) with the digit-group spaces removed ("0.755 4" -> "0.7554").
# Pinned here, not taken from delaysusp.studies.paper, so a wrong constant cannot check itself.
PRINTED_TABLE3 = {
    0.0: ("0.7554", "0.0036", "381.3165"),
    0.4: ("0.7260", "0.0061", "588.0177"),
    0.8: ("0.6731", "0.0046", "587.2757"),
    1.2: ("0.6896", "0.0053", "587.3433"),
}
PRINTED_TABLE4 = {
    0.024: ("1.0021", "0.0038", "503.2406"),
    0.025: ("1.3084", "0.0047", "841.0821"),
    0.026: ("9.3393", "0.0317", "7747.000"),
}
PRINTED_GROWTH = {  # body acceleration, travel, tire load [%]
    0.025: ("30.57", "23.68", "67.13"),
    0.026: ("831.97", "734.21", "1439.42"),
}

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


def test_files_exist_and_json_is_valid(reproduced):
    out = reproduced.out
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


def test_every_csv_has_header_and_rows(reproduced):
    out = reproduced.out
    csvs = sorted(out.glob("*.csv"))
    assert {p.stem for p in csvs} >= {"table3", "table4", "crossings", "paper_vs_computed"}
    for p in csvs:
        rows = list(csv.reader(p.open(encoding="utf-8")))
        assert len(rows) >= 2 and all(len(r) == len(rows[0]) for r in rows), p.name
        # every cell that looks like one number (a digit, no blank) parses as a float:
        # catches repr() of NumPy scalars, 'np.float64(0.5)'
        for row in rows[1:]:
            for cell in row:
                assert "np." not in cell and "float64" not in cell, (p.name, cell)
                if re.search(r"\d", cell) and not re.search(r"\s", cell):
                    float(cell)  # raises on anything else


def test_csv_cells_of_numpy_scalars():
    from delaysusp.report.tables import Column, Table

    t = Table(
        "x",
        "x",
        [Column(k, k) for k in "abcdefg"],
        [[np.float64(0.1), np.int64(3), 2, np.bool_(True), False, "s", None]],
    )
    assert t.to_csv().splitlines()[1] == "0.1,3,2,True,False,s,"


def test_stdout_summary_names_the_report(reproduced):
    out, stdout = reproduced.out, reproduced.stdout
    assert str(out / "report.html") in stdout
    assert "critical delay 0.025670 s" in stdout
    assert "0.051707 .. 0.091545" in stdout


def test_paper_constants_are_the_printed_strings():
    assert PAPER_TABLE3 == PRINTED_TABLE3
    assert PAPER_TABLE4 == PRINTED_TABLE4
    assert PAPER_TABLE4_GROWTH == PRINTED_GROWTH


def _excerpt_tables() -> list[list[list[str]]]:
    """Tables 3 and 4 of the excerpt: per table, the number cells of each row, in print order."""
    lines = PAPER_EXCERPT.read_text(encoding="utf-8").splitlines()
    text = [line for line in lines if not line.startswith("#")]
    tables: list[list[list[str]]] = []
    for line in text:
        if line.startswith("表"):
            tables.append([])
        cells = [re.sub(r"(?<=\d) (?=\d)", "", c).strip() for c in line.split("\t")[1:]]
        numbers = [c for c in cells if re.fullmatch(r"[\d.]+", c)]
        if tables and numbers:
            tables[-1].append(numbers)
    return tables


def test_pinned_strings_are_in_the_paper_text():
    table3, table4 = _excerpt_tables()
    # rows: one per output (Table 4: each followed by its growth row), columns: delays
    assert table3 == [[PRINTED_TABLE3[t][k] for t in PRINTED_TABLE3] for k in range(3)]
    expected4 = []
    for k in range(3):
        expected4.append([PRINTED_TABLE4[t][k] for t in PRINTED_TABLE4])
        expected4.append([PRINTED_GROWTH[t][k] for t in PRINTED_GROWTH])
    assert table4 == expected4


def test_every_printed_number_is_in_the_comparison(reproduced):
    out = reproduced.out
    rows = json.loads((out / "results.json").read_text(encoding="utf-8"))["paper_vs_computed"]
    printed = [r["paper"] for r in rows]
    # each pinned string once, in the row of its own cell
    for tno, table in ((3, PRINTED_TABLE3), (4, PRINTED_TABLE4)):
        for tau, cells in table.items():
            for name, c in zip(
                ("body acceleration", "suspension travel", "tire load"), cells, strict=True
            ):
                (row,) = [
                    r
                    for r in rows
                    if r["quantity"].startswith(f"Table {tno}, τ = {tau:g} s,")
                    and r["quantity"].endswith(name)
                ]
                assert row["paper"] == c
    for tau, cells in PRINTED_GROWTH.items():
        for name, c in zip(
            ("body acceleration", "suspension travel", "tire load"), cells, strict=True
        ):
            (row,) = [
                r
                for r in rows
                if r["quantity"].startswith(f"Table 4 growth, τ = {tau:g} s")
                and r["quantity"].endswith(name)
            ]
            assert row["paper"] == c
    assert len([p for p in printed if p]) == len(rows)
    assert {"7.4156", "9.3384", "74.1631", "95.38042", "-0.7192", "0.025"} <= set(printed)
    for r in rows:
        assert r["status"] in ("agrees", "close", "differs", "not printed")
        if r["status"] != "agrees":
            assert r["reason"], r["quantity"]
        assert r["proof"], r["quantity"]
    cos = [r for r in rows if r["quantity"].startswith("cos θ")]
    assert len(cos) == 4 and all("misprint" in r["reason"] for r in cos)
    assert all(r["ours"] == pytest.approx(-1000 / 1300) for r in cos)


def test_numbers_appear_in_html_and_markdown(reproduced):
    out = reproduced.out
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


@pytest.mark.slow
def test_reasons_and_claims(tmp_path, study):
    rows = compare_with_paper(study)
    crit = next(r for r in rows if r.quantity.startswith("critical delay"))
    assert crit.paper == "0.025" and crit.ours == pytest.approx(0.02567025, abs=1e-7)
    assert "rounding" in crit.reason
    assert study.critical_check.before == 0
    assert study.critical_check.after == 2
    for damping in study.dampings:
        assert all(c.agree for c in damping.segment_checks)
    for c in study.cr_unstable.crossing_checks:
        assert abs(c.root.real) < 1e-6 and c.root.imag == pytest.approx(c.omega, rel=1e-8)
    # Table cells within 2 % (bump fitted), growth ratios within 6 %
    for r in rows:
        if r.quantity.startswith("Table") and "growth" not in r.quantity:
            assert abs(r.rel_diff) < 0.02, r.quantity
        if "growth" in r.quantity:
            assert abs(r.rel_diff) < 0.06, r.quantity
    assert all(c.holds for c in paper_claims(study))
    share = study.spectrum("tire_load", 0.026).band_power.share
    assert math.isclose(sum(share), 1.0, rel_tol=1e-9)

    # --- replacement and interruption, with this study (no second computation) ---
    out = tmp_path / "rep"
    written = write_report(study, out)
    # a file an older version wrote (listed in the marker) goes; one of the user's stops the run
    write_marker(out, [*written.files, "stale.txt"])
    (out / "stale.txt").write_text("from an older run")
    before = (out / "report.html").read_bytes()
    write_report(study, out)
    assert not (out / "stale.txt").exists()  # replaced whole
    assert (out / "report.html").read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]  # no temp dirs left
    (out / "mine.txt").write_text("the user's")
    with pytest.raises(ForeignFilesError):
        write_report(study, out)
    assert (out / "mine.txt").is_file() and (out / "report.html").read_bytes() == before
    (out / "mine.txt").unlink()
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]

    calls = []

    def interrupt(done, total):
        calls.append(done)
        if done == 3:  # after the third figure
            raise KeyboardInterrupt

    write_marker(out, [*written.files, "stale.txt"])
    (out / "stale.txt").write_text("kept: the old report must survive")
    with pytest.raises(KeyboardInterrupt):
        write_report(study, out, progress=interrupt)
    assert (out / "stale.txt").is_file() and (out / "report.html").read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]

    fresh = tmp_path / "new"
    calls.clear()
    with pytest.raises(KeyboardInterrupt):
        write_report(study, fresh, progress=interrupt)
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


# ---------------------------------------------------------------------------
# the summary's sentences, against data computed another way
# ---------------------------------------------------------------------------


def _summary(study):
    from delaysusp.report.figures import REPORT_FIGURES
    from delaysusp.report.prose import report_blocks

    return report_blocks(study, REPORT_FIGURES)


def test_lift_off_sentence_counts_unloading_from_the_series(study, reproduced):
    car = study.car
    static = (car.sprung_mass + car.unsprung_mass) * 9.80665
    lifted = []
    for c in study.bump_cases:
        r = c.simulation
        load = car.tire_stiffness * (r.signals["z1"] - r.signals["road_displacement"])
        np.testing.assert_allclose(r.signals["tire_load"], load, rtol=1e-9, atol=1e-9)
        if load.max() > static:
            lifted.append((c.cr, c.tau))
    # the defect: c_r = 1300, tau = 0.024 s compresses the tire beyond the static load
    # (peak |.| ratio > 1) but never unloads it that far
    r = study.cr_unstable.case(0.024).simulation
    assert r.tire_load_peak_ratio > 1 and (1300.0, 0.024) not in lifted
    n = len(study.bump_cases)
    (item,) = [i for b in _summary(study) if b.kind == "ul" for i in b.items if "lift" in i]
    assert f"in {len(lifted)} of the {n} cases" in item
    page = (reproduced.out / "report.html").read_text(encoding="utf-8")
    assert f"in {len(lifted)} of the {n} cases" in page
    rows = list(csv.DictReader((reproduced.out / "cases.csv").open(encoding="utf-8")))
    assert sum(r["tire_lifts_off"] == "yes" for r in rows) == len(lifted)
    for row in rows:
        assert float(row["tire_liftoff_ratio"]) <= float(row["peak_abs_tire_load_ratio"]) + 1e-12


def test_crossing_sentence_names_the_right_frequencies(study):
    from delaysusp.analysis.roots import count_unstable_roots
    from delaysusp.model.quarter_car import quarter_car_dde

    a = study.cr_unstable.stability
    dde = quarter_car_dde(study.cr_unstable.car)
    # direction from an independent root count just before and after each first delay
    spectral = {}
    for c in a.crossings:
        t0 = c.delays[0]
        jump = count_unstable_roots(dde, t0 + 1e-4) - count_unstable_roots(dde, t0 - 1e-4)
        spectral[f"{c.omega:.2f}"] = jump // 2
    assert spectral == {"95.38": 1, "74.16": -1, "9.34": 1, "7.42": -1}
    (text,) = [b.text for b in _summary(study) if b.kind == "p" and "half-plane" in b.text]
    enter = re.search(
        r"enters the right half-plane at every delay τ_i,k of ω = ([^r]+) rad/s", text
    )
    leave = re.search(r"leaves it at every delay of ω = ([^r]+) rad/s", text)
    assert enter and leave, text
    assert set(re.findall(r"[\d.]+", enter.group(1))) == {k for k, d in spectral.items() if d > 0}
    assert set(re.findall(r"[\d.]+", leave.group(1))) == {k for k, d in spectral.items() if d < 0}
    assert "(1st and 3rd fastest, direction +1)" in text
    assert "(2nd and 4th fastest, direction −1)" in text


def test_stated_bounds_bound_the_data(reproduced):
    out = reproduced.out
    page = (out / "report.html").read_text(encoding="utf-8")

    def rel(name):
        rows = csv.DictReader((out / f"{name}.csv").open(encoding="utf-8"))
        return [100 * abs(float(r["rel_diff"])) for r in rows]

    t3, t4 = rel("table3"), rel("table4")
    m = re.search(r"within ([\d.]+) % \(Table 3\) and ([\d.]+) % \(all (\d+) cells\)", page)
    assert m, "bounds sentence"
    b3, ball, ncells = float(m.group(1)), float(m.group(2)), int(m.group(3))
    assert ncells == len(t3) + len(t4) == 21
    assert max(t3) <= b3 < max(t3) + 0.1
    assert max(t3 + t4) <= ball < max(t3 + t4) + 0.1
    shares = [
        100 * float(r["share_0_20_hz"])
        for r in csv.DictReader((out / "band_power.csv").open(encoding="utf-8"))
    ]
    low = float(re.search(r"0-20 Hz band carries at least ([\d.]+) %", page).group(1))
    assert min(shares) - 0.01 < low <= min(shares)


def test_later_windows_are_described_by_their_widths(study):
    (item,) = [i for b in _summary(study) if b.kind == "ul" for i in b.items if "stable again" in i]
    assert "narrow windows" not in item and "a few ms" not in item
    for lo, hi in study.cr_unstable.stability.stable_delay_intervals[1:]:
        assert f"{1000 * (hi - lo):.1f} ms wide" in item


def test_comparison_counts_add_up(reproduced):
    out, stdout = reproduced.out, reproduced.stdout
    rows = list(csv.DictReader((out / "paper_vs_computed.csv").open(encoding="utf-8")))
    printed = [r for r in rows if r["status"] != "not printed"]
    pattern = (
        r"(\d+) printed numbers \(\+(\d+) results? the paper states without a number\): "
        r"(\d+) agree within the paper's rounding, (\d+) within 3 %, (\d+) differ"
    )
    page = (out / "report.html").read_text(encoding="utf-8")
    md = (out / "report.md").read_text(encoding="utf-8")
    for text in (page, md, stdout):
        m = re.search(pattern, text.replace("&#x27;", "'"))
        assert m, text[:200]
        n, extra, agree, close, differ = map(int, m.groups())
        assert agree + close + differ == n == len(printed) == 41
        assert extra == len(rows) - len(printed) == 1
        assert (agree, close, differ) == tuple(
            sum(r["status"] == s for r in printed) for s in ("agrees", "close", "differs")
        )


def test_random_road_aw_resolves_the_peak_near_the_critical_delay(reproduced):
    from delaysusp.analysis.response import quarter_car_frequency_response
    from delaysusp.model.quarter_car import PAPER_TABLE2
    from delaysusp.model.roads import KMH, ISO8608Road
    from delaysusp.signals.comfort import weighted_rms_from_psd

    out = reproduced.out
    rows = list(csv.DictReader((out / "comfort.csv").open(encoding="utf-8")))
    (row,) = [r for r in rows if float(r["cr_N_s_m"]) == 1300 and float(r["tau_s"]) == 0.025]
    ours = float(row["random_road_aw_m_s2"])
    # independent: a far denser grid, extra-dense around the wheel-mode peak
    car = PAPER_TABLE2.with_adjustable_damping(1300.0)
    road = ISO8608Road(road_class="C", speed_m_s=50 * KMH)
    f = np.unique(np.concatenate([np.geomspace(0.05, 200.0, 40_000), np.linspace(13, 17, 40_000)]))
    h = quarter_car_frequency_response(car, 0.025, f).responses["body_acceleration"]
    ref = weighted_rms_from_psd(f, h, road.psd(f / road.speed_m_s) / road.speed_m_s)
    assert ours == pytest.approx(ref, rel=2e-4)
    assert ours == pytest.approx(3.1075, abs=5e-4)  # the 800-point grid gave 3.1163


def test_report_modes_are_those_of_mkdir_and_open(reproduced):
    from delaysusp._util.fileio import default_file_mode

    # the umask of this process (the fixture ran under it); 0755/0644 under umask 022.
    # Other umasks: tests/test_report_dir.py
    out = reproduced.out
    umask = 0o666 & ~default_file_mode()
    assert out.stat().st_mode & 0o777 == 0o777 & ~umask
    for p in out.iterdir():
        assert p.stat().st_mode & 0o777 == default_file_mode(), p.name


def test_impossible_destination_fails_before_the_study(tmp_path, capsys, monkeypatch):
    import delaysusp.studies.paper

    def boom(*a, **k):
        raise AssertionError("the study must not run")

    monkeypatch.setattr(delaysusp.studies.paper, "run_study", boom)
    blocker = tmp_path / "file"
    blocker.write_text("x")
    targets = [blocker / "sub" / "rep"]
    if Path("/proc").is_dir():
        targets.append(Path("/proc/delaysusp-x"))
    for target in targets:
        t0 = time.perf_counter()
        assert main(["reproduce", "--out", str(target), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert (
            err.startswith("delaysusp reproduce: error: cannot write the report")
            and err.count("\n") == 1
        )
        assert time.perf_counter() - t0 < 5
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]
