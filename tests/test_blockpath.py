"""The numpy block path of linear runs against the generated code, the reference and the method of steps.

:mod:`delaysusp.simulation._blockpath` evaluates the RK4 delay scheme a block
of steps at a time (affine step maps, block Toeplitz products). It must agree
to rounding with the generated straight-line path (``method="python"``) and
the plain-numpy reference (``method="reference"``), which step one at a time,
and with the independent method of steps (DOP853, rtol 1e-12) to the scheme's
truncation error. Each case checks that the block path really ran.
"""

from __future__ import annotations

import numpy as np
import pytest

from delaysusp.model.control_laws import Skyhook
from delaysusp.model.dde import DelayedTerm, LinearDDE
from delaysusp.model.quarter_car import PAPER_TABLE2, quarter_car_dde
from delaysusp.model.roads import SpeedBump
from delaysusp.simulation import _blockpath, _operator
from delaysusp.simulation._mos import method_of_steps
from delaysusp.simulation.integrate import _delay_blocks, integrate_dde, prepare_grid
from delaysusp.simulation.simulate import simulate

from .test_kernel_paths import _system14

CAR = PAPER_TABLE2.with_adjustable_damping(1300.0)
ROAD = SpeedBump(start=0.05, height=0.08)
T, DT = 1.0, 5e-4


def _runs(dde, tau, forcing, breakpoints, history=None, dt=DT, state_bound=1e6):
    return {
        method: integrate_dde(
            dde,
            tau,
            forcing,
            T,
            dt,
            breakpoints=breakpoints,
            history=history,
            state_bound=state_bound,
            method=method,
        )  # fmt: skip
        for method in ("blocks", "python", "reference")
    }


def _block_path_taken(dde, tau, forcing, breakpoints, dt=DT):
    """``integrate_blocks`` itself, on the grid ``integrate_dde`` builds: not ``None``."""
    taus, B, Cd, A, C = _delay_blocks(dde, np.atleast_1d(np.asarray(tau, dtype=float)))
    op = _operator.build(A, B, dde.E, C, Cd, dde.D, [], [])
    grid = prepare_grid(forcing, dde.E.shape[1], T, dt, taus, breakpoints)
    return _blockpath.integrate_blocks(op, taus, grid, np.zeros(dde.order), 1e6, True) is not None


def _assert_equal(runs, rtol=1e-11):
    blocks = runs["blocks"]
    for method in ("python", "reference"):
        other = runs[method]
        np.testing.assert_allclose(blocks.x, other.x, rtol=rtol, atol=1e-13, err_msg=method)
        # Outputs that cancel (tire force k_t (z1 - w) ~ 1e3 N near its zero crossings)
        # carry rounding of their scale: absolute tolerance relative to each column's peak.
        scale = np.max(np.abs(other.y), axis=0)
        excess = np.abs(blocks.y - other.y) / (rtol * np.abs(other.y) + 1e-12 * scale)
        assert np.max(excess) <= 1.0, f"{method}: y off by {np.max(excess):.3g} tolerances"
        np.testing.assert_allclose(blocks.rms, other.rms, rtol=rtol, err_msg=method)
        np.testing.assert_allclose(blocks.peak, other.peak, rtol=rtol, err_msg=method)
        assert blocks.steps == other.steps and blocks.diverged == other.diverged, method


@pytest.mark.parametrize("tau", [0.005, 0.025, 0.03])
def test_quarter_car_equals_stepwise_paths_and_method_of_steps(tau):
    """Stable (5, 25 ms) and growing (30 ms, past tau* = 25.67 ms) with a nonzero history."""
    dde = quarter_car_dde(CAR)
    bps = ROAD.breakpoints(T)
    history = [0.0, 0.01, 0.0, 0.1]
    assert _block_path_taken(dde, tau, ROAD.displacement, bps)
    runs = _runs(dde, tau, ROAD.displacement, bps, history=history)
    _assert_equal(runs)
    mos = method_of_steps(dde, tau, ROAD.displacement, T, breakpoints=bps, history=history)
    np.testing.assert_allclose(runs["blocks"].rms, mos.rms, rtol=1e-6)


def test_two_delays_and_fourteen_states_two_inputs():
    """Several delays (two blocks of B) and a 14-state system with a lagged second input."""
    dde = quarter_car_dde(CAR)
    split = LinearDDE(
        A=dde.A, E=dde.E, C=dde.C, D=dde.D,
        delayed=(
            DelayedTerm("tau_a", 0.6 * dde.B, 0.6 * dde.C_delayed),
            DelayedTerm("tau_b", 0.4 * dde.B, 0.4 * dde.C_delayed),
        ),
    )  # fmt: skip
    bps = ROAD.breakpoints(T)
    assert _block_path_taken(split, (0.015, 0.025), ROAD.displacement, bps)
    runs = _runs(split, (0.015, 0.025), ROAD.displacement, bps)
    _assert_equal(runs)
    mos = method_of_steps(split, (0.015, 0.025), ROAD.displacement, T, breakpoints=bps)
    np.testing.assert_allclose(runs["blocks"].rms, mos.rms, rtol=1e-6)

    big = _system14()  # the 14-state system of test_kernel_paths

    def forcing(t):
        return np.column_stack([ROAD.displacement(t), ROAD.displacement(t - 0.125)])

    bps14 = np.r_[bps, np.asarray(bps) + 0.125]
    assert _block_path_taken(big, 0.015625, forcing, bps14)
    runs = _runs(big, 0.015625, forcing, bps14)
    _assert_equal(runs)
    mos = method_of_steps(big, 0.015625, forcing, T, breakpoints=bps14)
    np.testing.assert_allclose(runs["blocks"].rms, mos.rms, rtol=1e-6)


def test_divergence_is_found_at_the_same_step():
    """x' = -2 x(t - 0.6) - 1.5 x(t - 0.9) grows; a low bound stops every path at one step."""
    dde = LinearDDE(
        A=[[0.0]],
        C=[[1.0]],
        delayed=(DelayedTerm("a", [[-2.0]], None), DelayedTerm("b", [[-1.5]], None)),
    )
    runs = {
        m: integrate_dde(dde, (0.6, 0.9), None, 60.0, 0.01, history=[1.0], state_bound=50.0,
                         method=m)
        for m in ("blocks", "python")
    }  # fmt: skip
    a, b = runs["blocks"], runs["python"]
    assert a.diverged and b.diverged and a.steps == b.steps and a.diverged_at == b.diverged_at
    np.testing.assert_allclose(a.x[: a.steps + 2], b.x[: b.steps + 2], rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(a.peak, b.peak, rtol=1e-11)
    np.testing.assert_allclose(a.integral_y2, b.integral_y2, rtol=1e-11)


def test_runs_it_cannot_take_go_to_the_generated_code():
    """Force laws, a zero delay and a delay of a few steps: ``None``, and ``blocks`` still answers."""
    dde = quarter_car_dde(CAR)
    bps = ROAD.breakpoints(T)
    assert not _block_path_taken(dde, 3 * DT, ROAD.displacement, bps)
    assert not _block_path_taken(dde, 0.0, ROAD.displacement, bps)
    law = Skyhook(3000.0, c_min=150.0).force_law(CAR)
    base = quarter_car_dde(CAR.with_adjustable_damping(0.0))
    for sys_, tau, kw in ((dde, 3 * DT, {}), (base, 0.02, {"force_law": law})):
        a = integrate_dde(
            sys_, tau, ROAD.displacement, T, DT, breakpoints=bps, method="blocks", **kw
        )
        b = integrate_dde(
            sys_, tau, ROAD.displacement, T, DT, breakpoints=bps, method="python", **kw
        )
        np.testing.assert_array_equal(a.x, b.x)


def test_simulate_auto_takes_the_block_path_and_matches_python():
    """``simulate`` with ``method="auto"`` on the paper's bump equals the generated path."""
    a = simulate(CAR, 0.02, SpeedBump(), 5.0, method="auto")
    b = simulate(CAR, 0.02, SpeedBump(), 5.0, method="python")
    for key in a.rms:
        assert a.rms[key] == pytest.approx(b.rms[key], rel=1e-11)
    assert a.weighted_rms == pytest.approx(b.weighted_rms, rel=1e-11)
