"""The background compile of a new pattern (:mod:`delaysusp.simulation._background`).

Issue 14, "no first-run wait": while a system's kernel is not in numba's cache,
runs stay uncompiled and a detached process compiles it; later runs find it
cached. Checked with real processes on empty caches: the job starts once, the
cache appears without the parent importing numba, and the lock keeps a second
compiler out.
"""

from __future__ import annotations

import sys
import time

import numpy as np
import pytest

from delaysusp.model.dde import DelayedTerm, LinearDDE
from delaysusp.simulation import _background, _codegen, _operator, integrate
from delaysusp.simulation._pypath import COST_PER_TERM


def _tiny_op():
    """x' = -x + 0.5 x(t - tau) + w, y = x: a small pattern (compiles in seconds)."""
    dde = LinearDDE(
        A=[[-1.0]], E=[[1.0]], C=[[1.0]], D=[[0.0]],
        delayed=(DelayedTerm("tau", [[0.5]], None),),
    )  # fmt: skip
    return _operator.build(dde.A, dde.B, dde.E, dde.C, dde.C_delayed, dde.D)


@pytest.fixture
def empty_caches(tmp_path, monkeypatch):
    monkeypatch.setenv("DELAYSUSP_KERNEL_DIR", str(tmp_path / "kernels"))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    monkeypatch.setenv("DELAYSUSP_BACKGROUND_COMPILE", "1")
    monkeypatch.setattr(_background, "_started", set())
    monkeypatch.setattr(_background, "_children", {})
    monkeypatch.setattr(integrate, "_python_spent", [0.0])
    return tmp_path


@pytest.mark.slow
def test_new_pattern_compiles_in_the_background_and_runs_stay_uncompiled(empty_caches):
    op = _tiny_op()
    nnz = sum(int(np.count_nonzero(M)) for M in (op.state, op.output, op.law_rows))
    # one run past the warm budget, far below the compile budget
    N = int(1.5 * integrate.PYTHON_BUDGET / (COST_PER_TERM * nnz))
    assert not _codegen.is_cached(op)
    numba_before = "numba" in sys.modules
    assert integrate._choose_path(N, op, [0.01]) == "python"
    assert _background.job_path(op).exists() or _codegen.is_cached(op)
    assert not _background.compile_in_background(op, [0.01])  # started once per pattern
    assert integrate._choose_path(N, op, [0.01]) == "python"  # no waiting meanwhile
    deadline = time.monotonic() + 300.0
    while not _codegen.is_cached(op) and time.monotonic() < deadline:
        time.sleep(0.5)
    assert _codegen.is_cached(op), "the background compile did not fill the cache in 300 s"
    assert ("numba" in sys.modules) == numba_before  # the parent never imported it for this
    assert integrate._choose_path(N, op, [0.01]) == "compiled"
    deadline = time.monotonic() + 30.0
    while _background.job_path(op).exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not _background.job_path(op).exists()


def test_a_held_lock_keeps_a_second_compiler_out(empty_caches):
    from filelock import FileLock

    op = _tiny_op()
    job = _background.job_path(op)
    job.parent.mkdir(parents=True)
    job.write_bytes(b"not read while the lock is held")
    with FileLock(str(job) + ".lock"):
        t0 = time.monotonic()
        assert _background.main([str(job)]) == 0
        assert time.monotonic() - t0 < 5.0
    assert job.exists() and not _codegen.is_cached(op)


def test_switched_off_by_the_environment(empty_caches, monkeypatch):
    monkeypatch.setenv("DELAYSUSP_BACKGROUND_COMPILE", "0")
    op = _tiny_op()
    assert not _background.compile_in_background(op, [0.01])
    assert not _background.job_path(op).exists()


def test_a_long_cold_run_still_compiles_in_the_foreground(empty_caches, monkeypatch):
    """A run that alone costs the uncompiled path more than compiling does: ``compiled``."""
    monkeypatch.setenv("DELAYSUSP_BACKGROUND_COMPILE", "0")
    op = _tiny_op()
    nnz = sum(int(np.count_nonzero(M)) for M in (op.state, op.output, op.law_rows))
    N = int(2 * integrate.COMPILE_BUDGET / (COST_PER_TERM * nnz))
    assert integrate._choose_path(N, op, [0.01]) == "compiled"


def test_block_path_work_starts_no_compile_below_the_compile_budget(empty_caches):
    """Linear runs (block path): a second of work starts nothing (it would slow a cold
    ``reproduce`` by 2.3 s, measured); past the compile budget the compile starts."""
    from delaysusp.simulation._blockpath import cost

    op = _tiny_op()
    per_step = cost(op, 1)
    N = int(1.0 / per_step)
    assert integrate._choose_path(N, op, [0.01], True) == "blocks"
    assert not _background.job_path(op).exists()
    N = int(2.5 * integrate.COMPILE_BUDGET / per_step)
    assert integrate._choose_path(N, op, [0.01], True) == "blocks"  # never a foreground compile
    assert _background.job_path(op).exists() or _codegen.is_cached(op)


def test_without_a_compile_under_way_many_cold_runs_compile_in_the_foreground(
    empty_caches, monkeypatch
):
    """Switched off (or failed): past the compile budget of uncompiled work, compile here,
    as before the background compile existed; with a child compiling, stay uncompiled."""
    op = _tiny_op()
    nnz = sum(int(np.count_nonzero(M)) for M in (op.state, op.output, op.law_rows))
    N = int(0.5 * integrate.PYTHON_BUDGET / (COST_PER_TERM * nnz))
    monkeypatch.setattr(integrate, "_python_spent", [2 * integrate.COMPILE_BUDGET])
    monkeypatch.setenv("DELAYSUSP_BACKGROUND_COMPILE", "0")
    assert integrate._choose_path(N, op, [0.01]) == "compiled"
    monkeypatch.setattr(_background, "compiling", lambda op: True)
    assert integrate._choose_path(N, op, [0.01]) == "python"
