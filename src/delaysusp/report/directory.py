"""The report directory: which one may be replaced, and how it is replaced without losses.

A report is built in a hidden directory beside its destination ``DIR``
(``.DIR.partial-<pid>-<random>``) and swapped into place at the end: an old
report at ``DIR`` moves aside into ``.DIR.old-<pid>-<random>/report``, the
new one is renamed to ``DIR``, and the old one is removed. Both hidden names
carry the PID of the run that owns them, so a later run can tell the
leftovers of a run that was killed (its PID is gone) from the work of a run
still going.

Rules, in the order a run applies them (:func:`recover_stranded`, then
:func:`check_replaceable`):

* ``DIR`` missing but a dead run's ``.DIR.old-*`` holds a report: the swap
  was cut between its two renames. That report is the previous ``DIR``; it
  is moved back (the newest one, if several).
* Dead runs' build directories are removed; their aside directories too
  once ``DIR`` holds a report that supersedes them.
* Only a directory holding a marker file (:data:`MARKER`, which lists the
  files the run wrote) or nothing at all is ever replaced. Anything else in
  it, a file or directory the user put there, makes the run refuse
  (:class:`ForeignFilesError`): replacing the report would delete it.

Modes: the build directory is made by ``os.mkdir`` and its files by ordinary
writes, so the report gets exactly the modes ``mkdir`` and ``open(path,
"w")`` give under the user's umask (0755/0644 under umask 022, 0700/0600
under 077). Nothing is chmod-ed afterwards.
"""

from __future__ import annotations

import contextlib
import errno
import glob
import json
import os
import re
import secrets
import shutil
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

__all__ = [
    "MARKER",
    "NotAReportError",
    "ForeignFilesError",
    "Recovery",
    "check_replaceable",
    "check_writable_parent",
    "foreign_files",
    "is_replaceable",
    "build_directory",
    "recover_stranded",
    "swap_into_place",
    "write_marker",
]

#: File that marks a directory as a delaysusp report and lists the files written with it.
MARKER = ".delaysusp-report"
_MARKER_HEADER = "written by delaysusp reproduce"
#: A hidden directory without a PID in its name (written before PIDs were) counts as
#: abandoned once it is this old [s]: a swap takes milliseconds.
_LEGACY_AGE = 60.0
_OWNED = re.compile(r"\.(partial|old)-(\d+)-[0-9a-z_]+$")
_LEGACY_OLD = re.compile(r"\.old-[0-9a-z_]+$")

#: Hidden directories this process is using right now (its own PID is alive, but a
#: directory of an earlier, failed call in the same process is still a leftover).
_IN_USE: set[Path] = set()


class NotAReportError(FileExistsError):
    """The output directory exists, is not empty and is not a delaysusp report."""


class ForeignFilesError(NotAReportError):
    """The output directory is a report but also holds files the report did not write.

    Attributes
    ----------
    path : Path
        The report directory.
    names : list of str
        The foreign entries, sorted; directories end in ``/``.
    """

    def __init__(self, path: Path, names: list[str]) -> None:
        self.path = path
        self.names = names
        super().__init__(f"{path} holds files that are not part of the report: {self.listing}")

    @property
    def listing(self) -> str:
        """The first few names, comma-separated, and how many more there are."""
        most = 5
        shown = ", ".join(self.names[:most])
        more = len(self.names) - most
        return shown if more <= 0 else f"{shown} and {more} more"


def write_marker(directory: Path, files: list[str]) -> None:
    """Mark ``directory`` as a report whose own files are ``files``."""
    lines = [_MARKER_HEADER, *sorted(files)]
    (directory / MARKER).write_text("\n".join(lines) + "\n", encoding="utf-8")


def _own_files(directory: Path) -> set[str]:
    """The files the report in ``directory`` wrote: its marker's list.

    A marker of an older version holds only its first line; then the list in
    ``results.json`` stands in. If neither can be read, no file but the
    marker counts as the report's own (the safe side: refuse, never delete).
    """
    lines = (directory / MARKER).read_text(encoding="utf-8", errors="replace").splitlines()
    names = {n for n in lines[1:] if n}
    if not names:
        with contextlib.suppress(OSError, ValueError, TypeError):
            listed = json.loads((directory / "results.json").read_text(encoding="utf-8"))["files"]
            names = {n for n in listed if isinstance(n, str)}
    return names | {MARKER}


def foreign_files(directory: str | Path) -> list[str]:
    """Entries of the report ``directory`` it did not write itself (directories end in ``/``)."""
    directory = Path(directory)
    own = _own_files(directory)
    found = []
    for p in directory.iterdir():
        if p.name in own and (p.is_file() or p.is_symlink()):
            continue
        found.append(p.name + "/" if p.is_dir() and not p.is_symlink() else p.name)
    return sorted(found)


def check_replaceable(path: str | Path) -> None:
    """Raise unless writing a report to ``path`` can delete nothing but an earlier report.

    Raises
    ------
    NotAReportError
        ``path`` is a file, or a non-empty directory without :data:`MARKER`.
    ForeignFilesError
        ``path`` is a report that also holds other files.
    """
    path = Path(path)
    if not path.exists() and not path.is_symlink():
        return
    if not path.is_dir():
        raise NotAReportError(f"{path} exists and is not a directory")
    if (path / MARKER).is_file():
        foreign = foreign_files(path)
        if foreign:
            raise ForeignFilesError(path, foreign)
    elif any(path.iterdir()):
        raise NotAReportError(f"{path} exists and is not a delaysusp report (no {MARKER} file)")


def is_replaceable(path: str | Path) -> bool:
    """``path`` is absent, an empty directory, or an earlier report with only its own files."""
    try:
        check_replaceable(path)
    except NotAReportError:
        return False
    return True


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


# ---------------------------------------------------------------------------
# hidden directories of runs, and what is left of dead ones
# ---------------------------------------------------------------------------


def _make_hidden(out: Path, kind: str) -> Path:
    """``.<name>.<kind>-<pid>-<random>`` beside ``out``, made by ``os.mkdir`` (umask applies)."""
    for _ in range(100):
        path = out.parent / f".{out.name}.{kind}-{os.getpid()}-{secrets.token_hex(4)}"
        try:
            os.mkdir(path)
        except FileExistsError:
            continue
        _IN_USE.add(path)
        return path
    raise FileExistsError(errno.EEXIST, f"no free name for a {kind} directory beside {out}")


@contextlib.contextmanager
def build_directory(out: Path) -> Iterator[Path]:
    """A new hidden directory beside ``out`` to build the report in; removed on any error."""
    tmp = _make_hidden(out, "partial")
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    finally:
        _IN_USE.discard(tmp)


def _abandoned(path: Path) -> bool:
    """``path`` is a hidden directory of a run that is gone."""
    m = _OWNED.search(path.name)
    if m is None:  # an older version's name without a PID: judge by age
        try:
            return time.time() - path.stat().st_mtime > _LEGACY_AGE
        except OSError:
            return False
    pid = int(m.group(2))
    if pid == os.getpid():
        return path not in _IN_USE
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:  # alive, someone else's
        return False
    return False


def _leftovers(out: Path, kind: str) -> list[Path]:
    pattern = f".{glob.escape(out.name)}.{kind}-*"
    found = [p for p in out.parent.glob(pattern) if p.is_dir() and not p.is_symlink()]
    if kind == "old":
        found = [p for p in found if _OWNED.search(p.name) or _LEGACY_OLD.search(p.name)]
    else:
        found = [p for p in found if _OWNED.search(p.name)]
    return sorted(p for p in found if _abandoned(p))


def _held_report(aside: Path) -> Path | None:
    """The report an aside directory holds, or None if it holds nothing worth keeping.

    Raises :class:`NotAReportError` if it holds anything else (never deleted).
    """
    entries = list(aside.iterdir())
    if not entries:
        return None
    report = aside / "report"
    if [p.name for p in entries] != ["report"] or not report.is_dir():
        raise NotAReportError(f"{aside} holds more than a moved-aside report")
    if (report / MARKER).is_file():
        return report
    if any(report.iterdir()):
        raise NotAReportError(f"{report} is not a delaysusp report")
    return None  # an empty directory moved aside


@dataclass
class Recovery:
    """What :func:`recover_stranded` found and did.

    Attributes
    ----------
    restored_from : Path or None
        Aside directory whose report was moved back to the destination.
    removed : list of Path
        Leftover directories of dead runs that were removed.
    kept : list of Path
        Leftovers that were kept: they hold files that are not a report, or
        the only copy of a report while the destination holds something else.
    """

    restored_from: Path | None = None
    removed: list[Path] = field(default_factory=list)
    kept: list[Path] = field(default_factory=list)


def recover_stranded(out: str | Path) -> Recovery:
    """Restore or remove what dead runs into ``out`` left beside it.

    If ``out`` is missing and a dead run's aside directory holds a report,
    that report (the newest) is renamed back to ``out``. Dead runs' build
    directories are removed; aside directories are removed once ``out`` is a
    report (theirs is superseded). Directories of runs still alive, and
    anything that is not a report, are left alone.
    """
    out = Path(out).absolute()
    done = Recovery()
    if not out.parent.is_dir():
        return done
    held: list[tuple[Path, Path | None]] = []
    for aside in _leftovers(out, "old"):
        try:
            held.append((aside, _held_report(aside)))
        except (NotAReportError, OSError):
            done.kept.append(aside)
    missing = not out.exists() and not out.is_symlink()
    reports = [(aside, r) for aside, r in held if r is not None]
    if missing and reports:
        aside, report = max(reports, key=lambda ar: (ar[1] / MARKER).stat().st_mtime)
        os.rename(report, out)
        done.restored_from = aside
    superseded = (out / MARKER).is_file()
    for aside, report in held:
        if report is None or superseded or aside == done.restored_from:
            shutil.rmtree(aside, ignore_errors=True)
            if aside != done.restored_from:
                done.removed.append(aside)
        else:
            done.kept.append(aside)
    for build in _leftovers(out, "partial"):
        shutil.rmtree(build, ignore_errors=True)
        done.removed.append(build)
    return done


def swap_into_place(tmp: Path, out: Path) -> None:
    """Rename the finished report ``tmp`` to ``out``; an old report there moves aside first.

    The old report is checked again once it is aside (a file added to it
    while the study ran is not lost): if it holds foreign files it is put
    back and :class:`ForeignFilesError` is raised.
    """
    if not out.exists() and not out.is_symlink():
        os.rename(tmp, out)
        return
    aside = _make_hidden(out, "old")
    try:
        os.rename(out, aside / "report")
        try:
            check_replaceable(aside / "report")
        except ForeignFilesError as exc:
            os.rename(aside / "report", out)
            raise ForeignFilesError(out, exc.names) from None
        try:
            os.rename(tmp, out)
        except BaseException:
            os.rename(aside / "report", out)  # put the previous report back
            raise
        shutil.rmtree(aside, ignore_errors=True)
    except BaseException:
        with contextlib.suppress(OSError):
            os.rmdir(aside)  # only if empty: a report still in it is recovered next run
        raise
    finally:
        _IN_USE.discard(aside)
