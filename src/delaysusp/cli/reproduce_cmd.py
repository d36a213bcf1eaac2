"""``delaysusp reproduce``: the paper's whole study as a report (HTML, markdown, PNG, CSV, JSON)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .._util.progress import ProgressCallback
from .common import CliError
from .options import add_quiet_option
from .progress import progress_bar

NAME = "reproduce"
HELP = "recompute the paper's whole study into an offline report (report.html, PNG, CSV, JSON)"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="report directory (created; an earlier report there is replaced whole, "
        "unless it also holds files of your own)",
    )
    add_quiet_option(parser)


def _part(bar: ProgressCallback | None, start: int, total: int) -> ProgressCallback | None:
    """A callback for one part of the run: its steps ``done`` count from ``start`` of ``total``."""
    if bar is None:
        return None
    return lambda done, _part_total: bar(start + done, total)


def _destination_error(out: Path, exc: Exception) -> CliError:
    """The one-line message for a destination that must not be replaced."""
    from ..report.directory import ForeignFilesError

    if isinstance(exc, ForeignFilesError):
        n = len(exc.names)
        return CliError(
            f"{out} is a delaysusp report but also holds {n} file{'s' * (n != 1)} it did "
            f"not write ({exc.listing}); replacing it would delete them: move them out, "
            "or choose another --out directory"
        )
    return CliError(f"{out} exists and is not a delaysusp report; choose a new or empty directory")


def _recover(out: Path) -> None:
    """Restore or remove what killed runs left beside ``out``; say what was done (stderr)."""
    from ..report.directory import recover_stranded

    try:
        done = recover_stranded(out)
    except OSError as exc:
        raise CliError(f"cannot write the report to {out}: {exc.strerror or exc}") from None
    if done.restored_from is not None:
        print(
            f"delaysusp reproduce: restored the previous report to {out} from "
            f"{done.restored_from.name} (an earlier run was killed while replacing it)",
            file=sys.stderr,
        )
    for kept in done.kept:
        print(
            f"delaysusp reproduce: warning: kept {kept}, left by an earlier run: "
            "it holds files that are not part of a report",
            file=sys.stderr,
        )


def _check_destination(out: Path) -> None:
    """Fail before computing the whole study."""
    from ..report.directory import NotAReportError, check_replaceable, check_writable_parent

    _recover(out)
    try:
        check_replaceable(out)
    except NotAReportError as exc:
        raise _destination_error(out, exc) from None
    try:
        check_writable_parent(out)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise CliError(f"cannot write the report to {out}: {reason}") from None


def run(args: argparse.Namespace) -> int:
    out = Path(args.out)
    _check_destination(out)

    from ..report.worker import report_worker

    t0 = time.perf_counter()
    with report_worker() as helper:  # starts first: its imports overlap ours
        from ..report.prose import comparison_counts_text
        from ..report.writer import WRITE_STEPS, NotAReportError, write_report
        from ..studies import paper

        total = paper.STUDY_STEPS + WRITE_STEPS
        with progress_bar("reproduce", quiet=args.quiet, unit="step") as bar:
            try:
                study = paper.run_study(progress=_part(bar, 0, total), executor=helper)
                written = write_report(
                    study, out, progress=_part(bar, paper.STUDY_STEPS, total), executor=helper
                )
            except NotAReportError as exc:  # files added while the study ran
                raise _destination_error(out, exc) from None
            except OSError as exc:
                raise CliError(f"cannot write the report to {out}: {exc}") from None
    seconds = time.perf_counter() - t0
    stable, unstable = study.cr_stable, study.cr_unstable
    windows = ", ".join(
        f"{lo:.6f} .. {hi:.6f}" for lo, hi in unstable.stability.stable_delay_intervals
    )
    counts = comparison_counts_text(paper.compare_with_paper(study))
    print(f"delaysusp reproduce: report written in {seconds:.1f} s")
    print(
        f"  c_r = {stable.cr:g} N*s/m: stable for every delay: {stable.stability.delay_independent}"
    )
    print(
        f"  c_r = {unstable.cr:g} N*s/m: critical delay {study.critical_delay:.6f} s "
        "(paper: 0.025 s)"
    )
    print(f"  c_r = {unstable.cr:g} N*s/m: stable delay windows [s]: {windows}")
    print(f"  paper vs computed: {counts} (reasons in the report)")
    print(f"  {len(written.files)} files in {written.dir}")
    print(f"  open {written.html}")
    return 0
