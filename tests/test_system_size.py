"""``simulate_system`` sizes a run with its kept series before allocating (review defect).

The integrator's estimate alone left out the uniform samples and per-signal
copies a result keeps: a 600 s linear full car was counted as 1.1 GB and took
about 2 GB. The estimate now bounds the peak ``tracemalloc`` measures, and the
CLI refuses the 600 s run with one line naming ``--duration`` and the limit.
"""

from __future__ import annotations

import contextlib
import io
import tracemalloc

import numpy as np
import pytest

from delaysusp.cli import main
from delaysusp.model.roads import SpeedBump
from delaysusp.model.vehicle import preset
from delaysusp.simulation import system


@pytest.mark.parametrize("method", ["blocks", "compiled"])
def test_estimate_bounds_the_measured_peak(monkeypatch, method):
    """A 20 s full car (28,409 steps): the peak stays under the estimate.

    Warmed up first, so that numba's own import and kernel load (tens of MB, once
    per process, not per node) are not counted.
    """
    dde = preset("full-car").dde
    seen = {}
    real = system._check_size

    def spy(dde, nodes, duration, output_series):
        seen["bytes"] = 8 * nodes * (
            4 * dde.order + dde.C.shape[0] + 3 * dde.E.shape[1] + 9
            + (2 * (dde.order + dde.C.shape[0]) + dde.E.shape[1] + 2)
        )  # fmt: skip
        return real(dde, nodes, duration, output_series)

    monkeypatch.setattr(system, "_check_size", spy)
    system.simulate_system(dde, 0.02, SpeedBump(), 1.0, road_input="all", method=method)
    tracemalloc.start()
    system.simulate_system(dde, 0.02, SpeedBump(), 20.0, road_input="all", method=method)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak <= seen["bytes"], (peak, seen["bytes"])


def test_a_run_over_the_byte_budget_is_refused_before_it_allocates():
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        status = main(["simulate", "--model", "full-car", "--duration", "600", "--json"])
    line = err.getvalue().strip().splitlines()[-1]
    assert status == 2 and "--duration" in line and "at most 1.5 GB" in line
    assert np.isfinite(float(line.split("(at most ")[-1].split(" s")[0]))
