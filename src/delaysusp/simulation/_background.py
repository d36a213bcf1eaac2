"""Compile a system's one-run kernel in a background process, so that no run waits for numba.

Compiling the generated kernel of a new operator pattern
(:mod:`delaysusp.simulation._codegen`) takes numba 15-100 s. The uncompiled
path runs meanwhile: once the runs of a process have cost the uncompiled path
:data:`~delaysusp.simulation.integrate.PYTHON_BUDGET` and the pattern is not in
numba's cache, :func:`compile_in_background` starts a detached interpreter
(``python -m delaysusp.simulation._background JOB``) that compiles the pattern
into the cache with one short run, and the next runs take the compiled kernel
as soon as :func:`delaysusp.simulation._codegen.is_cached` sees it. The child
outlives its parent (a finished CLI run still leaves the kernel for the next
one). A lock file per pattern (:mod:`filelock`) keeps two processes from
compiling the same pattern at once; ``DELAYSUSP_BACKGROUND_COMPILE=0`` turns
this off.
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np

from . import _codegen
from ._operator import Operator

__all__ = ["compile_in_background", "compiling", "job_path", "main"]

#: Patterns this process has started a compile for (keys of :func:`job_path`).
_started: set[str] = set()
#: The compiling children this process started, by job name.
_children: dict[str, subprocess.Popen] = {}


def job_path(op: Operator) -> Path:
    """The job file of ``op``'s pattern: beside its generated kernel in :func:`_codegen.kernel_dir`."""
    name, path = _codegen._module_path(op)
    return path.with_name(f"{name}.job")


def compile_in_background(op: Operator, taus) -> bool:
    """Start the detached compile of ``op``'s kernel; ``False`` if already started, off or cached.

    Parameters
    ----------
    op : Operator
        The system's operator (its pattern is what compiles).
    taus : array_like
        Its delays [s] (the short run that triggers the compile uses them).
    """
    if os.environ.get("DELAYSUSP_BACKGROUND_COMPILE", "1") == "0":
        return False
    job = job_path(op)
    if job.name in _started or _codegen.is_cached(op):
        return False
    _started.add(job.name)
    from .._util.fileio import atomic_write_bytes

    try:
        job.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(job, pickle.dumps((op, np.asarray(taus, dtype=float))))
        _children[job.name] = subprocess.Popen(
            [sys.executable, "-m", "delaysusp.simulation._background", str(job)],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,  # not stopped by the parent's Ctrl-C or exit
            env=dict(os.environ, DELAYSUSP_BACKGROUND_COMPILE="0"),
        )
    except OSError:  # no writable cache folder or no process: the runs stay uncompiled
        return False
    return True


def compiling(op: Operator) -> bool:
    """Whether a child this process started is still compiling ``op``'s pattern."""
    child = _children.get(job_path(op).name)
    return child is not None and child.poll() is None


def main(argv: list[str]) -> int:
    """The child: compile the job's pattern by one short compiled run, unless another process is."""
    from filelock import FileLock, Timeout

    from ._kernel_single import integrate_compiled
    from .grid import prepare_grid

    job = Path(argv[0])
    lock = FileLock(str(job) + ".lock")
    try:
        lock.acquire(timeout=0)
    except Timeout:
        return 0  # another process compiles this pattern
    try:
        if not job.exists():
            return 0
        op, taus = pickle.loads(job.read_bytes())  # noqa: S301 - our own job file
        if not _codegen.is_cached(op):
            step = max(float(np.min(taus[taus > 0])) if np.any(taus > 0) else 1e-3, 1e-3)
            grid = prepare_grid(None, op.m, 4 * step, step, taus, ())
            # the same argument types as every run, so the cached signature serves them
            integrate_compiled(op, taus, grid, np.zeros(op.n), 1e6, True)
        job.unlink(missing_ok=True)
    finally:
        lock.release()
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
