"""Shared session fixtures.

The paper study runs once per test run: :func:`reproduced` runs the real
``delaysusp reproduce`` CLI in-process and keeps the study it computed, which
:func:`study` hands to the tests that need the objects.
"""

from __future__ import annotations

import contextlib
import io
import os
import time
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import pytest
from threadpoolctl import threadpool_limits

if TYPE_CHECKING:
    from delaysusp.studies.paper import PaperStudy


# One BLAS thread per test process: pytest-xdist already runs a worker per core, and the
# many small eigenproblems (collocation, Routh, charts) only contend with more threads.
_BLAS_LIMIT = threadpool_limits(1)
# No detached numba compiles behind the suite's back (CI starts with empty kernel caches,
# so every new pattern would start one); tests/test_background_compile.py turns it on.
os.environ.setdefault("DELAYSUSP_BACKGROUND_COMPILE", "0")


class Reproduced(NamedTuple):
    """One ``delaysusp reproduce --quiet`` run."""

    out: Path  # the report directory
    stdout: str
    seconds: float
    study: PaperStudy  # the study the run computed and wrote


@pytest.fixture(scope="session")
def reproduced(tmp_path_factory) -> Reproduced:
    """One in-process ``delaysusp reproduce --quiet``, with the study it wrote."""
    from delaysusp.cli import main
    from delaysusp.studies import paper

    computed = []
    run_study = paper.run_study

    def run_and_keep(*args, **kwargs):
        computed.append(run_study(*args, **kwargs))
        return computed[-1]

    out = tmp_path_factory.mktemp("reproduce") / "report"
    buf = io.StringIO()
    t0 = time.perf_counter()
    with pytest.MonkeyPatch.context() as mp, contextlib.redirect_stdout(buf):
        mp.setattr(paper, "run_study", run_and_keep)
        status = main(["reproduce", "--out", str(out), "--quiet"])
    assert status == 0
    (study,) = computed
    return Reproduced(out, buf.getvalue(), time.perf_counter() - t0, study)


@pytest.fixture(scope="session")
def study(reproduced):
    """The :class:`~delaysusp.studies.paper.PaperStudy` that :func:`reproduced` wrote."""
    return reproduced.study
