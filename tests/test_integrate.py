"""RK4 delay integrator: order, exact solutions, breakpoints, compiled == reference, force laws."""

import warnings

import numpy as np
import pytest

from delaysusp.model.dde import LinearDDE
from delaysusp.model.force_law import ForceLaw
from delaysusp.model.quarter_car import PAPER_TABLE2, quarter_car_dde
from delaysusp.model.roads import SpeedBump, StepRoad
from delaysusp.simulation._mos import method_of_steps
from delaysusp.simulation.integrate import integrate_dde, node_grid

# A damped oscillator with delayed damping, forced so that x = (sin wt, w cos wt) for t >= 0
W, K, C0, DD = 3.0, 4.0, 0.5, 0.8
OSC = LinearDDE(
    A=[[0.0, 1.0], [-K, -C0]],
    B=[[0.0, 0.0], [0.0, -DD]],
    E=np.eye(2),
    C=[[1.0, 0.0]],
)
PHI = np.array([0.0, W])  # constant past = x(0), so the solution is continuous at 0


def _exact(t):
    t = np.asarray(t, dtype=float)
    return np.stack([np.sin(W * t), W * np.cos(W * t)], axis=-1)


def _forcing(tau):
    def w(t):
        t = np.asarray(t, dtype=float)
        s = _exact(t)
        ds = np.stack([W * np.cos(W * t), -W * W * np.sin(W * t)], axis=-1)
        sd = np.where((t - tau >= 0)[:, None], _exact(t - tau), PHI)
        return ds - s @ OSC.A.T - sd @ OSC.B.T

    return w


@pytest.mark.parametrize("tau", [0.137, 0.5])
def test_fourth_order_convergence(tau):
    """Error at T shrinks ~16x per halving of the step (tau not a multiple of h)."""
    errors = []
    for dt in (0.04, 0.02, 0.01):
        tr = integrate_dde(OSC, tau, _forcing(tau), 4.0, dt, breakpoints=[tau], history=PHI)
        errors.append(np.max(np.abs(tr.x[-1] - _exact(4.0))))
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all((ratios > 13) & (ratios < 19)), ratios


def test_constant_history_piecewise_polynomial_is_exact():
    """x' = -x(t - 1), x = 1 for t <= 0: a cubic on [2, 3] (method of steps by hand)."""
    dde = LinearDDE(A=[[0.0]], B=[[-1.0]], E=[[0.0]], C=[[1.0]])
    tr = integrate_dde(dde, 1.0, None, 3.0, 0.3, history=[1.0])  # 0.3 does not divide tau
    # nodes at the propagated breakpoints 1 and 2 although the grid is 0.3 k
    assert np.any(np.isclose(tr.t, 1.0)) and np.any(np.isclose(tr.t, 2.0))
    t = tr.t

    def exact(t):
        return np.where(
            t <= 1,
            1 - t,
            np.where(t <= 2, 1 - t + (t - 1) ** 2 / 2, 1 - t + (t - 1) ** 2 / 2 - (t - 2) ** 3 / 6),
        )

    np.testing.assert_allclose(tr.x[:, 0], exact(t), atol=1e-13)
    # int_0^3 x^2 dt by Simpson on exact polynomials (degree <= 6 -> not exact; 4th order)
    ref = method_of_steps(dde, 1.0, None, 3.0, history=[1.0])
    assert tr.integral_y2[0] == pytest.approx(ref.integral_y2[0], rel=1e-4)


def test_grid_includes_breakpoints_and_delay_copies():
    t, uniform, jumps, h = node_grid(1.0, 0.1, 0.33, breakpoints=[0.25])
    for b in (0.25, 0.33, 0.58, 0.66, 0.91, 0.99):
        assert np.min(np.abs(t - b)) < 1e-12
    np.testing.assert_allclose(t[uniform], np.arange(11) * 0.1, atol=1e-15)
    assert np.all(np.diff(t) > 0)
    assert t[jumps].tolist() == [0.25]


CASES = [
    (1300.0, 0.025, 1e-3),  # dt does not divide tau
    (1300.0, 0.0004, 1e-3),  # tau shorter than the step: iterated step
    (800.0, 0.0, 1e-3),  # no delay
    (800.0, 0.4, 7e-4),
]


@pytest.mark.parametrize(("cr", "tau", "dt"), CASES)
def test_compiled_equals_reference_path(cr, tau, dt):
    dde = quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(cr))
    road = SpeedBump(start=0.05)
    kw = dict(breakpoints=road.breakpoints(0.8), history=[0.001, 0.0, 0.0, 0.01])
    a = integrate_dde(dde, tau, road.displacement, 0.8, dt, **kw)
    b = integrate_dde(dde, tau, road.displacement, 0.8, dt, method="reference", **kw)
    np.testing.assert_allclose(a.x, b.x, rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(a.y, b.y, rtol=1e-11, atol=1e-10)
    np.testing.assert_allclose(a.integral_y2, b.integral_y2, rtol=1e-11)
    np.testing.assert_allclose(a.peak, b.peak, rtol=1e-11)


@pytest.mark.parametrize(
    ("tau", "dt"), [(0.0253, 1e-3), pytest.param(0.0004, 1e-3, marks=pytest.mark.slow), (0.0, 1e-3)]
)
def test_agrees_with_method_of_steps(tau, dt):
    """Steps not dividing tau, tau < step and tau = 0 against solve_ivp (DOP853, rtol 1e-12)."""
    dde = quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(1300.0))
    road = SpeedBump(start=0.1)
    T = 1.0
    tr = integrate_dde(dde, tau, road.displacement, T, dt, breakpoints=road.breakpoints(T))
    ref = method_of_steps(dde, tau, road.displacement, T, breakpoints=road.breakpoints(T))
    xr = ref.state(tr.t).T
    scale = np.max(np.abs(xr), axis=0)
    assert np.max(np.abs(tr.x - xr) / scale) < 2e-5
    np.testing.assert_allclose(tr.rms, ref.rms, rtol=2e-5)


def test_step_input_jump_kept_out_of_interpolation():
    """A jump of q: left/right limits separate, so the solution converges at 4th order."""
    dde = quarter_car_dde(PAPER_TABLE2)
    road = StepRoad(height=0.01, start=0.2037)
    ref = method_of_steps(dde, 0.03, road.displacement, 0.6, breakpoints=[0.2037])
    errs = []
    for dt in (2e-3, 1e-3):
        tr = integrate_dde(dde, 0.03, road.displacement, 0.6, dt, breakpoints=[0.2037])
        errs.append(np.max(np.abs(tr.x[-1] - ref.state(0.6)[:, 0])))
    assert errs[0] / errs[1] > 12


def _quarter_car_force_split(cr):
    """Same car with B = 0 and the delayed damper as a force law."""
    car = PAPER_TABLE2.with_adjustable_damping(cr)
    dde = quarter_car_dde(car)
    m1, m2 = car.unsprung_mass, car.sprung_mass
    b_force = np.array([0.0, 0.0, 1.0 / m1, -1.0 / m2])  # F pushes the wheel up, the body down
    d_force = np.array([-1.0 / m2, 0.0, 0.0])
    gd = np.array([0.0, 0.0, -cr, cr])  # F = c_r (z2' - z1')(t - tau)
    split = LinearDDE(
        A=dde.A, B=np.zeros((4, 4)), E=dde.E, C=dde.C, C_delayed=np.zeros((3, 4)), D=dde.D
    )
    return dde, split, b_force, d_force, gd


@pytest.mark.parametrize("method", ["compiled", "reference"])
def test_linear_force_law_reproduces_linear_dde(method):
    dde, split, b, d, gd = _quarter_car_force_split(1300.0)
    law = ForceLaw("clipped_linear", np.r_[-np.inf, np.inf, gd, np.zeros(4)], b, d)
    road = SpeedBump(start=0.05)
    kw = dict(breakpoints=road.breakpoints(1.0), method=method)
    lin = integrate_dde(dde, 0.025, road.displacement, 1.0, 1e-3, **kw)
    nl = integrate_dde(split, 0.025, road.displacement, 1.0, 1e-3, force_law=law, **kw)
    np.testing.assert_allclose(nl.x, lin.x, rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(nl.rms, lin.rms, rtol=1e-10)


def test_clipped_and_semiactive_laws_compiled_equals_reference():
    dde, split, b, d, gd = _quarter_car_force_split(1300.0)
    road = SpeedBump(start=0.05, height=0.08)
    fmax = 200.0
    laws = [
        ForceLaw("clipped_linear", np.r_[-fmax, fmax, gd, np.zeros(4)], b, d),
        # skyhook demand c_sky z2'(t - tau), damper bounds [300, 3000] N s/m on v = z2' - z1'
        ForceLaw("semiactive", np.r_[300.0, 3000.0, [0, 0, 0, 2500.0], [0, 0, -1.0, 1.0]], b, d),
    ]
    for law in laws:
        kw = dict(breakpoints=road.breakpoints(1.0), force_law=law)
        a = integrate_dde(split, 0.02, road.displacement, 1.0, 1e-3, **kw)
        r = integrate_dde(split, 0.02, road.displacement, 1.0, 1e-3, method="reference", **kw)
        np.testing.assert_allclose(a.x, r.x, rtol=1e-10, atol=1e-14)
        lin = integrate_dde(dde, 0.02, road.displacement, 1.0, 1e-3, breakpoints=[0.05])
        assert not np.allclose(a.x, lin.x)  # the law does change the response


def test_divergence_stops_cleanly_without_warnings():
    dde = quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(1300.0))
    road = SpeedBump()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for bound in (1e3, 1e100):
            tr = integrate_dde(
                dde,
                0.04,
                road.displacement,
                400.0,
                2e-3,
                breakpoints=[0.25, 0.358],
                state_bound=bound,
            )
            assert tr.diverged and 0 < tr.diverged_at < 400.0
            assert np.all(np.isfinite(tr.rms)) and np.all(np.isfinite(tr.peak))
            assert np.all(np.isfinite(tr.x[: tr.steps + 1]))
    stable = integrate_dde(dde, 0.02, road.displacement, 5.0, 2e-3, breakpoints=[0.25])
    assert not stable.diverged and stable.diverged_at is None


def test_invalid_arguments():
    dde = quarter_car_dde(PAPER_TABLE2)
    with pytest.raises(ValueError, match="tau"):
        integrate_dde(dde, -0.1, None, 1.0, 1e-3)
    with pytest.raises(ValueError, match="dt"):
        integrate_dde(dde, 0.1, None, 1.0, 0.0)
    with pytest.raises(ValueError, match="history"):
        integrate_dde(dde, 0.1, None, 1.0, 1e-3, history=[1.0])
    with pytest.raises(ValueError, match="state_bound"):
        integrate_dde(dde, 0.1, None, 1.0, 1e-3, state_bound=1e300)
    with pytest.raises(ValueError, match="method"):
        integrate_dde(dde, 0.1, None, 1.0, 1e-3, method="fast")
    with pytest.raises(ValueError):
        ForceLaw("magic", [0, 1], [1.0])


def test_runs_beyond_the_memory_bound_are_refused_before_allocating():
    """Issue 11: a huge step count is a one-line error that says how to stay within it."""
    from delaysusp.simulation.integrate import MAX_STEPS

    dde = quarter_car_dde(PAPER_TABLE2)
    with pytest.raises(ValueError, match=r"too many \(at most 5e\+06.*at most 0\.5 s at this step"):
        integrate_dde(dde, 0.01, None, 10.0, 1e-7)
    assert MAX_STEPS * 1e-7 == pytest.approx(0.5)
