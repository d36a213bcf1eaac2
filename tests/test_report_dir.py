"""The report directory (`delaysusp reproduce --out DIR`): foreign files, killed swaps, modes.

The report's content is replaced by a few small files (``fake_contents``),
so these tests exercise the directory rules without computing the study.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from delaysusp.cli import main
from delaysusp.report import directory, writer
from delaysusp.report.directory import (
    MARKER,
    ForeignFilesError,
    NotAReportError,
    recover_stranded,
    write_marker,
)
from delaysusp.report.writer import write_report


@pytest.fixture
def fake_contents(monkeypatch):
    """``write_report`` writes report.html (holding ``version``) and results.json, no study."""
    state = {"version": "v1", "during": None}

    def contents(study, tmp, progress, executor=None):
        (tmp / "report.html").write_text(state["version"], encoding="utf-8")
        (tmp / "results.json").write_text("{}\n", encoding="utf-8")
        if state["during"] is not None:
            state["during"]()
        files = ["report.html", "results.json"]
        write_marker(tmp, files)
        return files

    monkeypatch.setattr(writer, "_write_contents", contents)
    return state


def _no_study(monkeypatch):
    """The CLI's study must not run (its destination is refused before)."""
    import delaysusp.studies.paper

    def boom(*a, **k):
        raise AssertionError("the study must not run")

    monkeypatch.setattr(delaysusp.studies.paper, "run_study", boom)


def _interrupted_study(monkeypatch):
    """The CLI checks and recovers its destination, then the study is interrupted (exit 130)."""
    import delaysusp.studies.paper

    def interrupt(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(delaysusp.studies.paper, "run_study", interrupt)


def _hidden(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name.startswith("."))


# ---------------------------------------------------------------------------
# files of the user's own in a report directory
# ---------------------------------------------------------------------------


def test_report_with_foreign_files_is_refused_and_kept(tmp_path, fake_contents):
    out = tmp_path / "rep"
    write_report(None, out)
    (out / "notes.txt").write_text("mine")
    (out / "extra").mkdir()
    (out / "extra" / "data.csv").write_text("1,2")
    with pytest.raises(ForeignFilesError) as info:
        write_report(None, out)
    assert info.value.names == ["extra/", "notes.txt"]
    assert (out / "notes.txt").read_text() == "mine"
    assert (out / "extra" / "data.csv").read_text() == "1,2"
    assert (out / "report.html").read_text() == "v1"
    assert _hidden(tmp_path) == []


def test_cli_names_the_foreign_files_and_how_to_proceed(tmp_path, capsys, monkeypatch):
    _no_study(monkeypatch)
    out = tmp_path / "rep"
    out.mkdir()
    write_marker(out, ["report.html"])
    (out / "report.html").write_text("old")
    (out / "thesis.tex").write_text("precious")
    assert main(["reproduce", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("delaysusp reproduce: error:")
    assert "thesis.tex" in err and "move them out" in err and "--out" in err
    assert "report.html" not in err
    assert (out / "thesis.tex").read_text() == "precious"


def test_files_of_the_previous_report_are_replaced_whole(tmp_path, fake_contents):
    out = tmp_path / "rep"
    out.mkdir()
    write_marker(out, ["report.html", "old_figure.png"])  # an older version wrote another figure
    (out / "old_figure.png").write_bytes(b"png")
    fake_contents["version"] = "v2"
    write_report(None, out)
    assert sorted(p.name for p in out.iterdir()) == [MARKER, "report.html", "results.json"]
    assert (out / "report.html").read_text() == "v2"
    header, *listed = (out / MARKER).read_text().splitlines()
    assert header == "written by delaysusp reproduce" and listed == ["report.html", "results.json"]


def test_marker_of_an_older_version_falls_back_to_results_json(tmp_path, fake_contents):
    out = tmp_path / "rep"
    out.mkdir()
    (out / MARKER).write_text("written by delaysusp reproduce\n")  # no file list
    (out / "results.json").write_text(json.dumps({"files": ["report.html", "results.json"]}))
    (out / "report.html").write_text("old")
    assert directory.foreign_files(out) == []
    (out / "mine.txt").write_text("x")
    assert directory.foreign_files(out) == ["mine.txt"]
    (out / "results.json").write_text("not json")  # unreadable list: only the marker is ours
    assert directory.foreign_files(out) == ["mine.txt", "report.html", "results.json"]
    with pytest.raises(ForeignFilesError):
        write_report(None, out)


def test_a_file_added_while_the_study_runs_is_not_deleted(tmp_path, fake_contents):
    out = tmp_path / "rep"
    write_report(None, out)
    fake_contents["during"] = lambda: (out / "late.txt").write_text("written meanwhile")
    fake_contents["version"] = "v2"
    with pytest.raises(ForeignFilesError):
        write_report(None, out)
    assert (out / "late.txt").read_text() == "written meanwhile"
    assert (out / "report.html").read_text() == "v1"
    assert _hidden(tmp_path) == []


def test_a_directory_that_is_not_a_report_is_still_refused(tmp_path, fake_contents):
    victim = tmp_path / "home"
    victim.mkdir()
    (victim / "a.txt").write_text("a")
    with pytest.raises(NotAReportError) as info:
        write_report(None, victim)
    assert not isinstance(info.value, ForeignFilesError)
    empty = tmp_path / "empty"
    empty.mkdir()
    write_report(None, empty)  # an empty directory is fine
    assert (empty / MARKER).is_file()


# ---------------------------------------------------------------------------
# a run killed inside the swap
# ---------------------------------------------------------------------------


def _kill_inside_swap(monkeypatch, out: Path) -> None:
    """After the old report moved aside, every rename to ``out`` fails: the new one
    cannot go in and the old one cannot go back (as if the process died there)."""
    real = os.rename

    def rename(src, dst):
        if Path(dst) == out:
            raise SystemExit("killed")
        return real(src, dst)

    monkeypatch.setattr(directory.os, "rename", rename)


def test_report_stranded_by_a_killed_swap_is_restored(tmp_path, fake_contents, monkeypatch):
    out = tmp_path / "rep"
    write_report(None, out)
    fake_contents["version"] = "v2"
    with monkeypatch.context() as mp:
        _kill_inside_swap(mp, out)
        with pytest.raises(SystemExit):
            write_report(None, out)
    assert not out.exists()
    (aside,) = _hidden(tmp_path)
    assert (
        ".rep.old-" in aside and (tmp_path / aside / "report" / "report.html").read_text() == "v1"
    )

    done = recover_stranded(out)
    assert done.restored_from == tmp_path / aside and done.removed == []
    assert (out / "report.html").read_text() == "v1"
    assert _hidden(tmp_path) == []


def test_next_run_restores_then_replaces(tmp_path, fake_contents, monkeypatch):
    out = tmp_path / "rep"
    write_report(None, out)
    with monkeypatch.context() as mp:
        _kill_inside_swap(mp, out)
        with pytest.raises(SystemExit):
            write_report(None, out)
    fake_contents["version"] = "v3"
    write_report(None, out)
    assert (out / "report.html").read_text() == "v3"
    assert _hidden(tmp_path) == []


def test_cli_says_it_restored_the_report(tmp_path, fake_contents, monkeypatch, capsys):
    out = tmp_path / "rep"
    write_report(None, out)
    with monkeypatch.context() as mp:
        _kill_inside_swap(mp, out)
        with pytest.raises(SystemExit):
            write_report(None, out)
    _interrupted_study(monkeypatch)
    assert main(["reproduce", "--out", str(out), "--quiet"]) == 130
    err = capsys.readouterr().err
    assert f"restored the previous report to {out.absolute()}" in err
    assert (out / "report.html").read_text() == "v1"
    assert _hidden(tmp_path) == []


def test_aside_left_after_the_new_report_went_in_is_cleaned(tmp_path, fake_contents, monkeypatch):
    out = tmp_path / "rep"
    write_report(None, out)
    fake_contents["version"] = "v2"
    real = directory.shutil.rmtree

    def rmtree(path, *a, **k):  # killed between the second rename and the clean-up
        if ".old-" not in str(path):
            real(path, *a, **k)

    with monkeypatch.context() as mp:
        mp.setattr(directory.shutil, "rmtree", rmtree)
        write_report(None, out)
    (aside,) = _hidden(tmp_path)
    assert ".rep.old-" in aside
    fake_contents["version"] = "v3"
    write_report(None, out)
    assert (out / "report.html").read_text() == "v3"
    assert _hidden(tmp_path) == []


def test_sigkill_inside_the_swap_then_a_new_run(tmp_path):
    """A real ``kill -9`` between the two renames: the dead PID's directories are recovered."""
    out = tmp_path / "rep"
    child = textwrap.dedent(
        f"""
        import os, signal
        from pathlib import Path
        from delaysusp.report import directory

        out = Path({str(out)!r})
        out.mkdir()
        (out / "report.html").write_text("old")
        directory.write_marker(out, ["report.html"])
        with directory.build_directory(out) as tmp:
            (tmp / "report.html").write_text("new")
            directory.write_marker(tmp, ["report.html"])
            real = os.rename

            def rename(src, dst):
                if Path(dst) == out:
                    os.kill(os.getpid(), signal.SIGKILL)
                real(src, dst)

            os.rename = rename
            directory.swap_into_place(tmp, out)
        """
    )
    proc = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True)
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    hidden = _hidden(tmp_path)
    assert len(hidden) == 2 and not out.exists()
    assert any(".rep.partial-" in h for h in hidden) and any(".rep.old-" in h for h in hidden)
    done = recover_stranded(out)
    assert done.restored_from is not None and len(done.removed) == 1  # the build directory
    assert (out / "report.html").read_text() == "old"
    assert _hidden(tmp_path) == []


def test_directories_of_a_live_run_are_left_alone(tmp_path):
    out = tmp_path / "rep"
    live = os.getppid()  # the process that started this test: alive
    aside = tmp_path / f".rep.old-{live}-abcd1234"
    build = tmp_path / f".rep.partial-{live}-abcd1234"
    (aside / "report").mkdir(parents=True)
    write_marker(aside / "report", [])
    build.mkdir()
    done = recover_stranded(out)
    assert done.restored_from is None and done.removed == [] and done.kept == []
    assert not out.exists() and aside.is_dir() and build.is_dir()


def test_aside_of_an_older_version_is_restored_once_old(tmp_path):
    out = tmp_path / "rep"
    aside = tmp_path / ".rep.old-k3j_9x2q"  # tempfile.mkdtemp's name, no PID
    (aside / "report").mkdir(parents=True)
    (aside / "report" / "report.html").write_text("old")
    write_marker(aside / "report", ["report.html"])
    assert recover_stranded(out).restored_from is None  # could be a swap going on right now
    past = time.time() - 3600
    os.utime(aside, (past, past))
    assert recover_stranded(out).restored_from == aside
    assert (out / "report.html").read_text() == "old"
    assert _hidden(tmp_path) == []


def test_aside_holding_other_files_is_kept_with_a_warning(tmp_path, monkeypatch, capsys):
    _interrupted_study(monkeypatch)
    out = tmp_path / "rep"
    aside = tmp_path / ".rep.old-999999999-abcd1234"  # no such PID
    (aside / "report").mkdir(parents=True)
    (aside / "report" / "thesis.tex").write_text("precious")
    assert main(["reproduce", "--out", str(out), "--quiet"]) == 130
    err = capsys.readouterr().err
    assert f"warning: kept {aside}" in err
    assert (aside / "report" / "thesis.tex").read_text() == "precious"


# ---------------------------------------------------------------------------
# modes: what mkdir and an ordinary write give under the umask
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("umask", "dir_mode", "file_mode"),
    [(0o022, 0o755, 0o644), (0o077, 0o700, 0o600), (0o002, 0o775, 0o664)],
)
def test_report_modes_follow_the_umask(tmp_path, fake_contents, umask, dir_mode, file_mode):
    out = tmp_path / "rep"
    old = os.umask(umask)
    try:
        write_report(None, out)
        write_report(None, out)  # and when a report is replaced
    finally:
        os.umask(old)
    assert out.stat().st_mode & 0o777 == dir_mode
    for p in out.iterdir():
        assert p.stat().st_mode & 0o777 == file_mode, p.name
