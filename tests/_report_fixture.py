"""One `delaysusp reproduce` run shared by the report and browser tests (session scope)."""

from __future__ import annotations

import time

import pytest

from delaysusp.cli import main


@pytest.fixture(scope="session")
def reproduced(tmp_path_factory):
    """``(out_dir, stdout, seconds)`` of one in-process ``delaysusp reproduce --quiet``."""
    import contextlib
    import io

    out = tmp_path_factory.mktemp("reproduce") / "report"
    buf = io.StringIO()
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(buf):
        status = main(["reproduce", "--out", str(out), "--quiet"])
    assert status == 0
    return out, buf.getvalue(), time.perf_counter() - t0


@pytest.fixture(scope="session")
def study():
    """One :func:`delaysusp.studies.paper.run_study` (the same study ``reproduce`` writes)."""
    from delaysusp.studies.paper import run_study

    return run_study()
