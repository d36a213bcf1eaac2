"""Write the reproduction report directory: HTML, markdown, PNG, CSV and results.json, atomically.

:func:`write_report` builds the whole directory beside its destination and
renames it into place at the end: a run interrupted half-way leaves no
half-written report at ``DIR``, and a previous report there is replaced
whole. Only a directory marked as a report (:data:`MARKER`) that holds
nothing but its own files is ever replaced; :mod:`.directory` has the rules
and recovers what a killed run left.
"""

from __future__ import annotations

import json
from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path

from .._util.jsonclean import clean_json
from .._util.progress import ProgressCallback
from ..studies.paper import PaperStudy, compare_with_paper, paper_claims
from ..studies.paper.data import PAPER_REFERENCE
from .directory import (
    MARKER,
    ForeignFilesError,
    NotAReportError,
    build_directory,
    check_replaceable,
    check_writable_parent,
    is_replaceable,
    recover_stranded,
    swap_into_place,
    write_marker,
)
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
    "ForeignFilesError",
    "NotAReportError",
    "WrittenReport",
    "check_replaceable",
    "check_writable_parent",
    "is_replaceable",
    "write_report",
]

#: Title of the HTML page and the markdown file.
TITLE = "Delayed semi-active suspension: the paper's study reproduced"
#: Steps :func:`write_report` reports through ``progress``: each figure, then CSV, pages, JSON.
WRITE_STEPS = len(REPORT_FIGURES) + 3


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


def _write_contents(
    study: PaperStudy, tmp: Path, progress: ProgressCallback, executor: Executor | None = None
) -> list[str]:
    """Every file of the report into ``tmp``; returns their names."""
    figures = save_report_figures(study, tmp, progress=progress, executor=executor)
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
    write_marker(tmp, files)  # last: a directory with a marker is a whole report
    progress(done + 3, WRITE_STEPS)  # results.json
    return files


def write_report(
    study: PaperStudy,
    out_dir: str | Path,
    *,
    progress: ProgressCallback | None = None,
    executor: Executor | None = None,
) -> WrittenReport:
    """Write the whole report of ``study`` into ``out_dir``, replacing a previous report there.

    Everything is written into a hidden directory beside ``out_dir`` and
    renamed into place at the end; on any error or interruption that
    directory is removed and ``out_dir`` is left as it was. What killed runs
    left beside ``out_dir`` is restored or removed first
    (:func:`~.directory.recover_stranded`).

    Parameters
    ----------
    study : PaperStudy
        As returned by :func:`~delaysusp.studies.paper.run_study`.
    out_dir : str or Path
        Destination; must not exist, be empty, or hold an earlier report
        (a directory with the :data:`MARKER` file) and nothing else.
    progress : callable, optional
        ``progress(done, total)`` after each of :data:`WRITE_STEPS` steps.
    executor : concurrent.futures.Executor, optional
        Draws part of the figures meanwhile (:func:`~.figures.save_report_figures`).

    Returns
    -------
    WrittenReport

    Raises
    ------
    NotAReportError
        ``out_dir`` exists and is something else (never deleted).
    ForeignFilesError
        ``out_dir`` is a report that also holds files it did not write
        (never deleted).
    """
    out = Path(out_dir).absolute()
    recover_stranded(out)  # first: it may restore the report a killed run moved aside
    check_replaceable(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    report = progress if progress is not None else (lambda _done, _total: None)
    with build_directory(out) as tmp:
        report(0, WRITE_STEPS)
        done = lambda k, _n: report(k, WRITE_STEPS)  # noqa: E731
        files = _write_contents(study, tmp, done, executor=executor)
        swap_into_place(tmp, out)
    return WrittenReport(out, out / "report.html", out / "report.md", out / "results.json", files)
