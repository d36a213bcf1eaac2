"""What the explorer keeps between updates, and that what it keeps is never stale.

* A move of the delay keeps the model and its exact analysis (independent of the
  delay, read at it): no crossing analysis runs, neither for the verdict nor for the
  frequency response's stability flag.
* After a walk over every kind of input, each part equals a fresh state's at the same
  point (computed with no cache), and the response's flag equals the exact analysis
  over ``[0, tau]`` (:func:`~delaysusp.analysis.response.is_stable`).
* The chart and its cache live in ``explore/chart.py``; ``explore/state.py`` is
  under 600 lines.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

import delaysusp.analysis.response as response
import delaysusp.explore.state as state_module
from delaysusp.explore.chart import ChartCache
from delaysusp.explore.state import ExploreState


def _count_analyses(monkeypatch) -> list:
    calls: list = []
    real = state_module.analyze_dde_stability

    def counted(*args, **kwargs):
        calls.append(args[1:])
        return real(*args, **kwargs)

    monkeypatch.setattr(state_module, "analyze_dde_stability", counted)

    def no_second_analysis(*args, **kwargs):
        raise AssertionError("frequency_response ran its own stability analysis")

    monkeypatch.setattr(response, "is_stable", no_second_analysis)
    return calls


def test_a_delay_move_runs_no_crossing_analysis(monkeypatch):
    s = ExploreState("half-car")
    s.evaluate()
    calls = _count_analyses(monkeypatch)
    for tau in (0.03, 0.031, 0.05):
        s.set_value("tau", tau)
        r = s.evaluate()
        assert r.errors == {}
        assert r.response.stable == r.stable
    assert calls == []
    s.set_value("front_adjustable_damping", s.values["front_adjustable_damping"] + 10.0)
    assert s.evaluate().errors == {}
    assert len(calls) == 1  # a parameter move: one analysis, shared by verdict and response


def _walk(s: ExploreState) -> None:
    damping = s.x
    s.evaluate()
    s.set_value("tau", 0.05)
    s.evaluate()
    s.set_value(damping, s.values[damping] + 200.0)
    s.evaluate()
    s.set_road("sine")
    s.evaluate()
    s.set_value("tau_max", 0.4)
    s.evaluate()
    s.set_value("tau", 0.031)
    s.set_road("bump", 20.0)
    s.set_value("duration", 2.0)


@pytest.mark.parametrize("model", ["quarter-car", "half-car"])
def test_after_a_walk_every_part_equals_a_fresh_states(model):
    s = ExploreState(model)
    _walk(s)
    got = s.evaluate()
    fresh = ExploreState(
        model,
        dict(s.values),
        tau=s.tau,
        tau_max=s.tau_max,
        road=s.road,
        speed_kmh=s.speed_kmh,
        duration=s.duration,
    ).evaluate()
    assert got.errors == {} and fresh.errors == {}
    assert (got.verdict, got.unstable_roots) == (fresh.verdict, fresh.unstable_roots)
    assert got.critical_delay == fresh.critical_delay
    assert got.stability.stable_delay_intervals == fresh.stability.stable_delay_intervals
    assert_allclose(got.roots.roots, fresh.roots.roots, rtol=1e-9)
    for name, h in fresh.response.responses.items():
        assert_allclose(got.response.responses[name], h, rtol=1e-12)
    assert got.response.stable == fresh.response.stable
    assert got.simulation.rms == fresh.simulation.rms
    assert got.comfort == fresh.comfort


@pytest.mark.parametrize("model,tau", [("quarter-car", 0.024), ("quarter-car", 0.026),
                                       ("half-car", 0.02), ("half-car", 0.2)])  # fmt: skip
def test_the_responses_flag_is_the_exact_analysis_at_tau(model, tau):
    s = ExploreState(model, tau=tau)
    r = s.evaluate()
    assert r.response.stable == response.is_stable(s.dde(), tau)  # its own analysis on [0, tau]
    assert r.response.stable == r.stable


def test_the_chart_cache_is_its_own_module():
    assert isinstance(ExploreState()._charts, ChartCache)
    src = Path(state_module.__file__).read_text()
    assert "_compute_chart" not in src and "def _chart_cache_key" not in src
    assert src.count("\n") < 600


def test_a_changed_model_is_never_read_from_the_cache():
    s = ExploreState("quarter-car")
    a = s.dde()
    assert s.dde() is a  # kept while nothing changes
    s.set_value("adjustable_damping", 1500.0)
    b = s.dde()
    assert b is not a and not np.array_equal(a.B, b.B)
