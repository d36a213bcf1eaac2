"""Write the reproduction report directory: HTML, markdown, PNG, CSV and results.json, atomically.

:func:`write_report` builds the whole directory beside its destination and
renames it into place at the end: a run interrupted half-way leaves no
half-written report at ``DIR``, and a previous report there is replaced
whole. Only a directory marked as a report (:data:`MARKER`) is ever replaced.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import re
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

from .._util.jsonclean import clean_json
from .._util.progress import ProgressCallback
from ..studies.paper import PaperStudy, compare_with_paper, paper_claims
from ..studies.paper.data import PAPER_REFERENCE
from .environment import environment
from .figures import REPORT_FIGURES, save_report_figures
from .html import render_html
from .markdown import render_markdown
from .prose import report_blocks
from .tables import report_tables

__all__ = [
    "MARKER",
    "TITLE",
    "WRITE_STEPS",
    "NotAReportError",
    "WrittenReport",
    "is_replaceable",
    "check_writable_parent",
    "write_report",
]

#: File that marks a directory as a delaysusp report (only such a directory is replaced).
MARKER = ".delaysusp-report"
#: Title of the HTML page and the markdown file.
TITLE = "Delayed semi-active suspension: the paper's study reproduced"
#: Steps :func:`write_report` reports through ``progress``: each figure, then CSV, pages, JSON.
WRITE_STEPS = len(REPORT_FIGURES) + 3


class NotAReportError(FileExistsError):
    """The output directory exists, is not empty and is not a delaysusp report."""


@dataclass(frozen=True)
class WrittenReport:
    """Where :func:`write_report` put the report.

    Attributes
    ----------
    dir : Path
        The report directory.
    html, markdown, json : Path
        ``report.html``, ``report.md`` and ``results.json`` in it.
    files : list of str
        Every file name in it (the marker file aside).
    """

    dir: Path
    html: Path
    markdown: Path
    json: Path
    files: list[str]


def is_replaceable(path: Path) -> bool:
    """``path`` is absent, an empty directory, or an earlier report (has :data:`MARKER`)."""
    if not path.exists():
        return True
    if not path.is_dir():
        return False
    return (path / MARKER).is_file() or not any(path.iterdir())


def check_writable_parent(out: str | Path) -> None:
    """Raise :class:`OSError` unless a report directory can be created at ``out``.

    Probes the nearest existing ancestor of ``out`` with a temporary
    directory, so an impossible destination fails before the study runs.
    """
    out = Path(out).absolute()
    base = out.parent
    while not base.exists():
        if base.parent == base:
            break
        base = base.parent
    if not base.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, f"{base} is not a directory")
    try:
        probe = tempfile.mkdtemp(prefix=f".{out.name}.probe-", dir=base)
    except OSError as exc:
        raise OSError(exc.errno, f"cannot create a directory in {base} ({exc.strerror})") from None
    os.rmdir(probe)


def _remove_stale_partials(parent: Path, name: str) -> None:
    """Remove leftovers of killed runs into the same directory (their process is gone)."""
    for p in parent.glob(f".{name}.partial-*"):
        m = re.search(r"\.partial-(\d+)-", p.name)
        if not m:
            continue
        pid = int(m.group(1))
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(p, ignore_errors=True)
        except PermissionError:
            pass


def _publish_modes(out: Path) -> None:
    """World-readable report: 0755 directories, 0644 files (mkdtemp makes 0700).

    Applied to the finished temporary directory just before it is renamed into
    place, so the report never appears at its final name with private modes.
    """
    os.chmod(out, 0o755)
    for root, dirs, files in os.walk(out):
        for d in dirs:
            os.chmod(os.path.join(root, d), 0o755)
        for f in files:
            os.chmod(os.path.join(root, f), 0o644)


def _write_contents(study: PaperStudy, tmp: Path, progress: ProgressCallback) -> list[str]:
    """Every file of the report into ``tmp``; returns their names."""
    figures = save_report_figures(study, tmp, progress=progress)
    done = len(figures)
    rows = compare_with_paper(study)
    claims = paper_claims(study)
    tables = report_tables(study, rows, claims)
    for t in tables:
        (tmp / f"{t.name}.csv").write_text(t.to_csv(), encoding="utf-8")
    progress(done + 1, WRITE_STEPS)  # tables (CSV)
    blocks = report_blocks(study, figures, rows=rows, claims=claims, tables=tables)
    (tmp / "report.md").write_text(render_markdown(blocks, TITLE), encoding="utf-8")
    (tmp / "report.html").write_text(render_html(blocks, TITLE), encoding="utf-8")
    progress(done + 2, WRITE_STEPS)  # report.html, report.md
    files = sorted(p.name for p in tmp.iterdir()) + ["results.json"]
    results = {
        "generator": "delaysusp reproduce",
        "environment": environment(),
        "paper": PAPER_REFERENCE,
        "paper_vs_computed": [r.to_dict() for r in rows],
        "claims": [c.to_dict() for c in claims],
        "study": study.to_dict(),
        # the frequency-response grid is in frequency_response.csv only (size)
        "tables": {t.name: t.to_dict() for t in tables if t is not tables.frequency_response},
        "files": files,
    }
    text = json.dumps(clean_json(results), indent=1, allow_nan=False, ensure_ascii=False)
    (tmp / "results.json").write_text(text + "\n", encoding="utf-8")
    (tmp / MARKER).write_text("written by delaysusp reproduce\n", encoding="utf-8")
    progress(done + 3, WRITE_STEPS)  # results.json
    return files


def _swap_into_place(tmp: Path, out: Path) -> None:
    """Rename ``tmp`` to ``out``; an old report there moves aside first and goes last."""
    if not out.exists():
        os.rename(tmp, out)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
    os.rename(out, old / "report")
    try:
        os.rename(tmp, out)
    except BaseException:
        os.rename(old / "report", out)  # put the previous report back
        raise
    shutil.rmtree(old, ignore_errors=True)


def write_report(
    study: PaperStudy,
    out_dir: str | Path,
    *,
    progress: ProgressCallback | None = None,
) -> WrittenReport:
    """Write the whole report of ``study`` into ``out_dir``, replacing a previous report there.

    Everything is written into a hidden directory beside ``out_dir`` and
    renamed into place at the end; on any error or interruption that
    directory is removed and ``out_dir`` is left as it was.

    Parameters
    ----------
    study : PaperStudy
        As returned by :func:`~delaysusp.studies.paper.run_study`.
    out_dir : str or Path
        Destination; must not exist, be empty, or hold an earlier report
        (a directory with the :data:`MARKER` file).
    progress : callable, optional
        ``progress(done, total)`` after each of :data:`WRITE_STEPS` steps.

    Returns
    -------
    WrittenReport

    Raises
    ------
    NotAReportError
        ``out_dir`` exists and is something else (never deleted).
    """
    out = Path(out_dir).absolute()
    if not is_replaceable(out):
        raise NotAReportError(
            f"{out} exists and is not a delaysusp report (no {MARKER} file); "
            "choose a new or empty directory"
        )
    parent = out.parent
    parent.mkdir(parents=True, exist_ok=True)
    _remove_stale_partials(parent, out.name)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.partial-{os.getpid()}-", dir=parent))
    report = progress if progress is not None else (lambda _done, _total: None)
    try:
        report(0, WRITE_STEPS)
        files = _write_contents(study, tmp, lambda done, _n: report(done, WRITE_STEPS))
        _publish_modes(tmp)  # the modes it keeps under its final name
        _swap_into_place(tmp, out)
    except BaseException:
        with contextlib.suppress(OSError):
            shutil.rmtree(tmp, ignore_errors=True)
        raise
    return WrittenReport(out, out / "report.html", out / "report.md", out / "results.json", files)
