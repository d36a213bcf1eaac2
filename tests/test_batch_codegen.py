"""The generated batched kernel against the independent numpy reference and the method of steps.

The batched kernel (:func:`delaysusp.simulation._kernel.rk4_batch`, code from
:func:`delaysusp.simulation._codegen.batch_source`) runs many systems at once,
the run index innermost. The reference is the plain-numpy path of
:mod:`delaysusp.simulation.integrate` (``method="reference"``, written
independently, one step at a time); both run the same scheme, so they agree to
rounding (rtol 1e-12). The scheme at the default step agrees with the method of
steps (:func:`delaysusp.simulation._mos.method_of_steps`, DOP853 at rtol 1e-12)
to its truncation error (1e-6 relative in the RMS, as in test_kernel_paths.py).
The uncompiled fallback (each run through the one-run source of the same
pattern) must give the very numbers of the compiled kernel.
"""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest

from delaysusp.model.control_laws import OnOffSkyhook, Skyhook
from delaysusp.model.quarter_car import PAPER_TABLE2, quarter_car_dde
from delaysusp.model.roads import SpeedBump
from delaysusp.simulation import _codegen, _kernel, _operator
from delaysusp.simulation._mos import method_of_steps
from delaysusp.simulation.integrate import (
    _delay_blocks,
    integrate_batch,
    integrate_dde,
    law_blocks,
    prepare_grid,
    resolve_law_delays,
)

ROAD = SpeedBump(start=0.05, height=0.08)
T, DT = 1.0, 5e-4


def _road(duration):
    return ROAD.displacement, ROAD.breakpoints(duration)


def _batch(
    ddes, tau, laws_of=None, history=None, dt=DT, duration=T, path="compiled", road=_road, **kw
):
    """``integrate_batch`` of one system per entry of ``ddes`` (one grid), on ``path``."""
    laws_of = laws_of or [()] * len(ddes)
    d, ld = resolve_law_delays(ddes[0], tau, laws_of[0])
    taus = _delay_blocks(ddes[0], d, ld)[0]
    forcing, bps = road(duration)
    grid = prepare_grid(forcing, ddes[0].E.shape[1], duration, dt, taus, bps)
    ops = []
    for dde, laws in zip(ddes, laws_of, strict=True):
        taus, B, Cd, A, C = _delay_blocks(dde, d, ld)
        ops.append(_operator.build(A, B, dde.E, C, Cd, dde.D, laws, law_blocks(taus, ld)))
    phi = np.zeros((ddes[0].order, len(ddes))) if history is None else history
    old = _kernel.PATH
    _kernel.PATH = path
    try:
        return integrate_batch(ops, taus, grid, phi, **kw)
    finally:
        _kernel.PATH = old


def _reference(dde, tau, laws=(), history=None, dt=DT, duration=T, bound=1e3, road=_road):
    forcing, bps = road(duration)
    return integrate_dde(
        dde, tau, forcing, duration, dt, breakpoints=bps, force_laws=laws, history=history,
        method="reference", state_bound=bound, store=False,
    )  # fmt: skip


def _assert_equal_to_reference(run, ddes, tau, laws_of=None, history=None, dt=DT, **kw):
    laws_of = laws_of or [()] * len(ddes)
    for q, (dde, laws) in enumerate(zip(ddes, laws_of, strict=True)):
        h = None if history is None else history[:, q]
        ref = _reference(dde, tau, laws, h, dt, **kw)
        assert run.steps[q] == ref.steps and run.diverged[q] == ref.diverged, q
        np.testing.assert_allclose(run.integral_y2[:, q], ref.integral_y2, rtol=1e-12)
        np.testing.assert_allclose(run.peak[:, q], ref.peak, rtol=1e-12)
        if run.x.shape[0] == ref.x.shape[0] and not ref.diverged:
            np.testing.assert_allclose(run.x[:, :, q], ref.x, rtol=1e-12, atol=1e-13)


CARS = [PAPER_TABLE2.with_adjustable_damping(c) for c in (600.0, 1000.0, 1300.0)]


def test_quarter_cars_with_histories_equal_the_reference_and_the_method_of_steps():
    ddes = [quarter_car_dde(c) for c in CARS]
    hist = np.array([[0.0, 0.01, -0.02], [0.01, 0.0, 0.03], [0.0, 0.1, 0.0], [0.1, 0.0, -0.2]])
    run = _batch(ddes, 0.025, history=hist, states=True)
    assert not run.diverged.any()
    _assert_equal_to_reference(run, ddes, 0.025, history=hist)
    bps = ROAD.breakpoints(T)
    for q, dde in enumerate(ddes):
        mos = method_of_steps(dde, 0.025, ROAD.displacement, T, breakpoints=bps, history=hist[:, q])
        rms = np.sqrt(run.integral_y2[:, q] / T)
        np.testing.assert_allclose(rms, mos.rms, rtol=1e-6)


def test_divergence_stops_each_run_at_its_own_step_and_a_ring_changes_nothing():
    """The stiffest cars diverge with this delay (bound 5): each stops alone, the rest go on."""
    cars = [PAPER_TABLE2.with_adjustable_damping(c) for c in np.linspace(600, 2600, 6)]
    ddes = [quarter_car_dde(c) for c in cars]
    run = _batch(ddes, 0.03, duration=3.0, dt=1e-3, state_bound=5.0, states=False)
    assert run.diverged.any() and not run.diverged.all()
    assert len(set(run.steps[run.diverged].tolist())) > 1  # not all at one step
    _assert_equal_to_reference(run, ddes, 0.03, dt=1e-3, duration=3.0, bound=5.0)
    full = _batch(ddes, 0.03, duration=3.0, dt=1e-3, state_bound=5.0, states=True)
    assert run.x.shape[0] < full.x.shape[0] // 10
    np.testing.assert_array_equal(run.integral_y2, full.integral_y2)
    np.testing.assert_array_equal(run.steps, full.steps)


def test_uncompiled_fallback_gives_the_compiled_numbers():
    ddes = [quarter_car_dde(c) for c in CARS]
    for states in (True, False):
        a = _batch(ddes, 0.025, states=states, store=True)
        b = _batch(ddes, 0.025, states=states, store=True, path="uncompiled")
        for name in ("integral_y2", "peak", "steps", "diverged", "y"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
        if states:
            np.testing.assert_array_equal(a.x, b.x)


def test_a_small_cold_batch_runs_uncompiled(monkeypatch, tmp_path):
    """No cached kernel and little work: the runs go uncompiled, nothing is compiled."""
    monkeypatch.setenv("DELAYSUSP_KERNEL_DIR", str(tmp_path / "k"))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "n"))
    monkeypatch.setattr(_kernel, "_spent", [0.0])
    monkeypatch.setattr(_codegen, "_compiled", {})  # nothing loaded in this process either
    called = []
    monkeypatch.setattr(_kernel, "_run_compiled", lambda *a: called.append(1))
    ddes = [quarter_car_dde(c) for c in CARS]
    run = _batch(ddes, 0.025, path=None, duration=0.2)
    assert not called and not any(tmp_path.glob("n/*"))
    _assert_equal_to_reference(run, ddes, 0.025, duration=0.2)


@pytest.mark.slow  # a compile of the no-delay kernel on a cold cache
def test_no_delay_batch_equals_the_reference():
    ddes = [quarter_car_dde(c) for c in CARS]
    run = _batch(ddes, 0.0, states=True)
    _assert_equal_to_reference(run, ddes, 0.0)


@pytest.mark.slow  # a compile of each law pattern on a cold cache
@pytest.mark.parametrize("tau", [2e-4, 0.02])  # shorter than the step (iterated), longer
def test_force_laws_and_short_delays_equal_the_reference(tau):
    base = quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(0.0))
    laws_of = [
        [Skyhook(3000.0, c_min=150.0).force_law(PAPER_TABLE2)],
        [Skyhook(1500.0, c_min=300.0).force_law(PAPER_TABLE2)],
    ]
    run = _batch([base, base], tau, laws_of, states=True)
    _assert_equal_to_reference(run, [base, base], tau, laws_of)
    onoff = [[OnOffSkyhook(c_min=100.0).force_law(PAPER_TABLE2)]] * 2
    run = _batch([base, base], tau, onoff, states=False)
    _assert_equal_to_reference(run, [base, base], tau, onoff)


@pytest.mark.slow  # a 14-state pattern with four delays compiles for about a minute
def test_full_car_four_laws_on_four_delays_equals_the_reference():
    sys.path.insert(0, os.path.dirname(__file__))
    from test_kernel_paths import FULL_DELAYS, _corner_laws, _vehicle

    dde, forcing, bps, _ = _vehicle("full-car", "per-corner")  # the rear wheels lag
    base, laws = _corner_laws(dde, ["passive", "semiactive", "clipped", "onoff"])
    delays = dict(zip(dde.delay_names, FULL_DELAYS, strict=True))

    def road(duration):
        return forcing, bps[bps < duration]

    other = type(base)(
        A=1.01 * base.A, E=base.E, C=base.C, D=base.D, delayed=base.delayed,
        output_names=base.output_names,
    )  # fmt: skip
    kw = dict(duration=0.4, road=road)
    run = _batch([base, other], delays, [laws, laws], states=True, **kw)
    _assert_equal_to_reference(run, [base, other], delays, [laws, laws], **kw)
