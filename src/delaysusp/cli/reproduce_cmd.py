"""``delaysusp reproduce``: the paper's whole study as a report (HTML, markdown, PNG, CSV, JSON)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .common import CliError

NAME = "reproduce"
HELP = "recompute the paper's whole study into an offline report (report.html, PNG, CSV, JSON)"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="report directory (created; an earlier report there is replaced whole)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar on stderr")


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from ..report.figures import REPORT_FIGURES
    from ..report.html import (
        WRITE_STEPS_AFTER_FIGURES,
        NotAReportError,
        check_writable_parent,
        comparison_counts_text,
        is_replaceable,
    )
    from ..studies.paper import STUDY_STEPS, compare_with_paper, run_study

    out = Path(args.out)
    # fail before computing the whole study
    if not is_replaceable(out):
        raise CliError(
            f"{out} exists and is not a delaysusp report; choose a new or empty directory"
        )
    try:
        check_writable_parent(out)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise CliError(f"cannot write the report to {out}: {reason}") from None
    t0 = time.perf_counter()
    total = STUDY_STEPS + len(REPORT_FIGURES) + WRITE_STEPS_AFTER_FIGURES
    bar = tqdm(
        total=total,
        desc="reproduce",
        unit="step",
        file=sys.stderr,
        disable=args.quiet,
        dynamic_ncols=True,
        leave=False,
    )

    def tick(label: str) -> None:
        bar.set_postfix_str(label, refresh=False)
        bar.update()

    from ..report.html import write_report

    try:
        study = run_study(on_step=tick)
        written = write_report(study, out, on_step=tick)
    except NotAReportError as exc:
        raise CliError(str(exc)) from None
    except OSError as exc:
        raise CliError(f"cannot write the report to {out}: {exc}") from None
    finally:
        bar.close()
    seconds = time.perf_counter() - t0
    rows = compare_with_paper(study)
    a = study.stability[1300.0]
    windows = ", ".join(f"{lo:.6f} .. {hi:.6f}" for lo, hi in a.stable_delay_intervals)
    print(f"delaysusp reproduce: report written in {seconds:.1f} s")
    print(f"  c_r = 800 N*s/m: stable for every delay: {study.stability[800.0].delay_independent}")
    print(f"  c_r = 1300 N*s/m: critical delay {study.critical_delay:.6f} s (paper: 0.025 s)")
    print(f"  c_r = 1300 N*s/m: stable delay windows [s]: {windows}")
    print(f"  paper vs computed: {comparison_counts_text(rows)} (reasons in the report)")
    print(f"  {len(written['files'])} files in {written['dir']}")
    print(f"  open {written['html']}")
    return 0
