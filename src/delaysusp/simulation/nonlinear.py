"""Time-domain simulation of a delay system with a nonlinear right-hand side (real dampers).

:func:`simulate_nonlinear` integrates a :class:`~delaysusp.model.nonlinear.NonlinearDDE`
``x' = f(x(t), x(t - tau), w(t))`` over a road (or a flat one) from a constant or
given past, and returns the states, the outputs ``g(x, x(t - tau), w)``, their
RMS and peak values and whether and when the run diverged; the quarter car
with a damper model of :mod:`delaysusp.model.dampers` is one such system.

Method
------
The scheme of :mod:`delaysusp.simulation.integrate` (which solves the linear
delay systems), with ``f`` in place of the linear operator:

* Classical RK4 on the node grid of :func:`~delaysusp.simulation.integrate.node_grid`:
  the uniform grid ``k h`` plus the road's breakpoints and their delay copies
  ``b + k tau`` (and ``k tau``, where the past meets the solution), so no step
  straddles a jump of the input or of a low derivative.
* Delayed values ``x(s - tau)`` from the cubic Hermite interpolant of the
  stored nodes and their derivatives (left and right limits kept apart at
  input jumps), error ``O(h^4)``; ``s - tau <= 0`` reads the past (a constant
  or the given function). ``tau = 0``: ``x(t - 0) = x(t)``. ``0 < tau < h``:
  the delayed argument falls inside the step, which is iterated with its own
  interpolant (Euler predictor, 3 corrections).
* First same as last: the derivative at a step's start is the previous end's
  unless the input jumps there; 4 evaluations of ``f`` a step.
* Outputs, RMS (Simpson per step, the midpoint from the interpolant) and
  peaks are computed after the run on all nodes at once with the vectorised
  ``g``: the same values the linear integrator accumulates step by step, so
  a damper model that is linear gives :func:`~delaysusp.simulation.simulate.simulate`'s
  results to rounding (tested to 1e-8).
* Step: :func:`nonlinear_step`. Damper models are smooth (Bingham's sign is
  smoothed, see :mod:`delaysusp.model.dampers`) except the passive band and
  the saturation's kinks, where the local order drops (no event location;
  errors stay ``O(h^2)`` per kink crossing, and the tests bound them).
* Divergence: the run stops at the first node where a state is non-finite or
  beyond ``state_bound`` [SI] in magnitude.

Paths: ``"point"`` steps in Python floats through the system's ``point_rhs``
(about 50 us a step for the quarter car on the shared machine; no numba);
``"array"`` calls the vectorised numpy ``rhs`` on ``(n,)`` arrays (any
:class:`NonlinearDDE`, a few times slower); ``"compiled"`` runs the numba
kernel of :mod:`delaysusp.simulation._damper_kernel` (the quarter car of
:func:`~delaysusp.model.dampers.nonlinear_quarter_car` with a constant
past; 20 times faster than ``"point"``, needed for the Bouc--Wen damper's
10 us steps). ``"auto"`` takes ``"point"`` (or ``"array"``) unless that would
cost more than loading the cached kernel (0.3 s) or, before the kernel is in
numba's cache, compiling it (3 s): no run waits for a compile the Python path
would beat (:func:`~delaysusp.simulation.nonlinear_cost.choose_compiled`; the
memory a run holds, :func:`~delaysusp.simulation.nonlinear_cost.run_bytes`, is
bounded). The tests check the paths against each other and against
``scipy.integrate.solve_ivp`` (method of steps over delay intervals, tight
tolerances).

The record of a run is :class:`~delaysusp.simulation.nonlinear_result.NonlinearSimulation`;
the steady oscillation of a long run,
:func:`~delaysusp.simulation.nonlinear_steady.simulated_steady_state` (both
re-exported here).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Literal

import numpy as np

from ..model.dde import LinearDDE
from ..model.nonlinear import NonlinearDDE
from ..model.roads import Road
from .integrate import (
    DEFAULT_STATE_BOUND,
    MAX_RUN_BYTES,
    MAX_STATE_BOUND,
    MAX_STEP_PHASE,
    PHASE_TOLERANCE,
    RK4_STABILITY_LIMIT,
    default_step,
    prepare_grid,
)
from .nonlinear_cost import POINT_COST as POINT_COST  # re-exported
from .nonlinear_cost import choose_compiled, run_bytes
from .nonlinear_result import NonlinearSimulation
from .nonlinear_steady import simulated_steady_state

__all__ = [
    "NonlinearSimulation",
    "simulate_nonlinear",
    "simulate_damper",
    "nonlinear_step",
    "History",
    "simulated_steady_state",
]

#: Largest ``h r`` for the damper's own (real, decaying) rates ``r`` [1].
DAMPER_RATE_STEP = 0.5

History = Sequence[float] | np.ndarray | Callable[[float], Sequence[float]] | None
Path = Literal["auto", "point", "array", "compiled"]


def _fastest_linear(system: NonlinearDDE) -> LinearDDE | None:
    step_system = system.metadata.get("step_system")
    if isinstance(step_system, LinearDDE):
        return step_system
    return system.linearization if isinstance(system.linearization, LinearDDE) else None


def nonlinear_step(
    system: NonlinearDDE, delay: float, max_frequency: float = 0.0, duration: float = 20.0
) -> float:
    """Default RK4 step [s] for ``system``.

    The linear rule of :func:`~delaysusp.simulation.integrate.default_step`
    (RK4 phase error over the run below ``PHASE_TOLERANCE``, ``h omega <= 0.1``,
    ``h <= tau``) applied to the system's linear stand-in
    (``metadata["step_system"]`` or ``linearization``: the quarter car with
    the damper's small-motion damping) or, without one, to the Jacobians at
    the equilibrium (the largest ``|lambda|`` of ``df/dx`` and
    ``df/dx + df/dx_delayed``); then at most ``0.1 / r`` for the fastest rate
    ``r = metadata["fastest_rate"]`` [1/s] of the damper's own dynamics
    (Bouc--Wen's ``eta`` and hysteresis slope, the tanh model's slope):
    ``h r <=`` :data:`DAMPER_RATE_STEP`. These rates are real (a decay, not an
    oscillation, so no phase error accumulates): at ``h r = 0.5`` RK4's
    local error is ``(h r)^5 / 120 = 2.6e-4`` of a mode that decays e-fold in
    two steps, well inside its stability limit ``h r < 2.78``.
    """
    lin = _fastest_linear(system)
    if lin is not None:
        h = default_step(lin, delay, max_frequency, duration)
    else:
        eq = system.equilibrium
        w0 = np.zeros(system.m)
        Jx, Jd = system.jacobians_at(eq, eq, w0)
        omega = max(
            float(np.max(np.abs(np.linalg.eigvals(Jx)))),
            float(np.max(np.abs(np.linalg.eigvals(Jx + Jd)))),
            2.0 * math.pi * float(max_frequency),
            1e-6,
        )
        span = max(omega * float(duration), 1.0)
        h = min(MAX_STEP_PHASE, (120.0 * PHASE_TOLERANCE / span) ** 0.25) / omega
        if delay > 0:
            h = min(h, float(delay))
    rate = float(system.metadata.get("fastest_rate", 0.0))
    if rate > 0:
        h = min(h, DAMPER_RATE_STEP / rate)
    return h


def _history(system: NonlinearDDE, history: History):
    """``(phi(s) -> list, x0 list, constant list or None)`` from a constant or a callable past."""
    n = system.n
    if callable(history):

        def phi(s):
            v = np.asarray(history(s), dtype=float).ravel()
            if v.shape != (n,) or not np.all(np.isfinite(v)):
                raise ValueError(f"history(t) must give {n} finite numbers, got {v!r} at t = {s:g}")
            return v.tolist()

        return phi, phi(0.0), None
    if history is None:
        const = system.equilibrium.astype(float).tolist()
    else:
        arr = np.asarray(history, dtype=float).ravel()
        if arr.shape != (n,) or not np.all(np.isfinite(arr)):
            raise ValueError(f"history must be {n} finite numbers (one per state), got {history!r}")
        const = arr.tolist()
    return (lambda s: const), const, const


def _integrate(f, n, t, ws, wm, we, tau, phi, x0, bound):
    """RK4 with Hermite history on lists of floats; returns ``(X, Fs, Fe, steps, diverged)``."""
    N = len(t) - 1
    rn = range(n)
    delay = tau > 0.0
    X, Fs, Fe = [x0], [], []
    jp = [0]

    def delayed(s, icur, x):
        if not delay:
            return x
        sd = s - tau
        if sd <= 0.0:
            return phi(sd)
        j = jp[0]
        while j < icur and t[j + 1] < sd:
            j += 1
        jp[0] = j
        hj = t[j + 1] - t[j]
        u = (sd - t[j]) / hj
        um = 1.0 - u
        h00, h10 = (1.0 + 2.0 * u) * um * um, u * um * um * hj  # cubic Hermite weights
        h01, h11 = u * u * (3.0 - 2.0 * u), u * u * (u - 1.0) * hj
        a, fa, b, fb = X[j], Fs[j], X[j + 1], Fe[j]
        return [h00 * a[k] + h10 * fa[k] + h01 * b[k] + h11 * fb[k] for k in rn]

    for i in range(N):
        t0 = t[i]
        h = t[i + 1] - t0
        x = X[i]
        overlap = delay and h > tau
        if i > 0 and not overlap and ws[i] == we[i - 1]:  # first same as last
            k1 = Fe[i - 1]
        else:
            k1 = f(x, delayed(t0, i - 1 if i > 0 else 0, x), ws[i])
        Fs.append(k1)
        iters = 1
        if overlap:  # tau < h: the step with its own interpolant (predictor, 3 corrections)
            iters = 4
            X.append([x[k] + h * k1[k] for k in rn])
            Fe.append(k1)
        else:
            X.append(None)
            Fe.append(None)
        j0 = jp[0]
        for _ in range(iters):
            jp[0] = j0
            x2 = [x[k] + 0.5 * h * k1[k] for k in rn]
            d2 = delayed(t0 + 0.5 * h, i, x2)
            k2 = f(x2, d2, wm[i])
            x3 = [x[k] + 0.5 * h * k2[k] for k in rn]
            k3 = f(x3, d2 if delay else x3, wm[i])
            x4 = [x[k] + h * k3[k] for k in rn]
            d4 = delayed(t0 + h, i, x4)
            k4 = f(x4, d4, we[i])
            xe = [x[k] + h / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]) for k in rn]
            X[i + 1] = xe
            if overlap:
                jp[0] = j0
                d4 = delayed(t0 + h, i, xe)
            Fe[i] = f(xe, d4 if delay else xe, we[i])
        if not all(abs(v) <= bound for v in xe):  # also catches NaN
            return X, Fs, Fe, i, True
    return X, Fs, Fe, N, False


def _delayed_array(s, tau, t, X, Fs, Fe, steps, phi, x_now, const=None):
    """``x(s - tau)`` for an array of times ``s`` from the Hermite interpolant, shape (n, len(s))."""
    if tau == 0.0:
        return x_now
    sd = s - tau
    out = np.empty((X.shape[1], s.size))
    past = sd <= 0.0
    if past.any():
        if const is not None:
            out[:, past] = np.asarray(const, float)[:, None]
        else:
            for k in np.flatnonzero(past):
                out[:, k] = phi(float(sd[k]))
    idx = np.flatnonzero(~past)
    if idx.size:
        q = sd[idx]
        j = np.clip(np.searchsorted(t[: steps + 1], q, side="left") - 1, 0, max(steps - 1, 0))
        hj = t[j + 1] - t[j]
        u = (q - t[j]) / hj
        um = 1.0 - u
        w00, w10 = (1.0 + 2.0 * u) * um * um, u * um * um * hj
        w01, w11 = u * u * (3.0 - 2.0 * u), u * u * (u - 1.0) * hj
        val = X[j] * w00[:, None]
        val += Fs[j] * w10[:, None]
        val += X[j + 1] * w01[:, None]
        val += Fe[j] * w11[:, None]
        out[:, idx] = val.T
    return out


def simulate_nonlinear(
    system: NonlinearDDE,
    delay: float,
    duration: float,
    *,
    road: Road | None = None,
    dt: float | None = None,
    history: History = None,
    output_series: bool = True,
    state_bound: float = DEFAULT_STATE_BOUND,
    path: Path = "auto",
) -> NonlinearSimulation:
    """Integrate ``system`` with delay ``tau`` over ``[0, duration]`` (module docstring: Method).

    Parameters
    ----------
    system : NonlinearDDE
        One input (the road displacement ``q`` [m]) or none used.
    delay : float
        ``tau`` [s], >= 0.
    duration : float
        ``T`` [s], > 0.
    road : Road, optional
        Road input; ``None`` is a flat road (``q = 0``).
    dt : float, optional
        Step [s] (rounded down to divide ``duration``); default :func:`nonlinear_step`.
        A step beyond RK4's stability limit for the linear stand-in's fastest mode is refused.
    history : array_like of n floats or callable, optional
        The past ``x(t)``, ``t <= 0``: a constant state, or ``t -> x`` (``x(0)`` its value at 0).
        Default: the equilibrium.
    output_series : bool
        Keep the uniform samples (``False``: RMS and peaks only).
    state_bound : float
        Divergence threshold on ``|x_k|`` [SI].
    path : {"auto", "point", "array"}
        Python floats through ``system.point_rhs``, or numpy ``system.rhs``.

    Returns
    -------
    NonlinearSimulation

    Raises
    ------
    ValueError
        A bad delay, duration, step, history, bound or path (one line naming it).
    """
    tau, duration = float(delay), float(duration)
    if not (math.isfinite(tau) and tau >= 0):
        raise ValueError(f"tau must be finite and >= 0 [s], got {delay!r}")
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be finite and > 0 [s], got {duration!r}")
    if not (0 < state_bound <= MAX_STATE_BOUND):
        raise ValueError(f"state_bound must be in (0, {MAX_STATE_BOUND:g}], got {state_bound!r}")
    if path not in ("auto", "point", "array", "compiled"):
        raise ValueError(f"path must be 'auto', 'point', 'array' or 'compiled', got {path!r}")
    if system.m != 1:
        raise ValueError(f"a road drives one input; this system has {system.m}")
    fmax = road.max_frequency if road is not None else 0.0
    if dt is None:
        dt = nonlinear_step(system, tau, fmax, duration)
    else:
        dt = float(dt)
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be finite and > 0 [s], got {dt!r}")
        lin = _fastest_linear(system)
        if lin is not None:
            from .integrate import fastest_mode

            # the car's modes, and the damper's own rate at its reference motion (Bouc-Wen
            # steps of 8e-5 s, beyond this, diverge on the speed bump; 4e-5 s does not)
            omega = max(fastest_mode(lin), float(system.metadata.get("fastest_rate", 0.0)))
            if omega * dt > RK4_STABILITY_LIMIT:
                raise ValueError(
                    f"dt = {dt:g} s is beyond RK4's stability limit for this system (fastest "
                    f"rate {omega:.4g} 1/s, of the car's modes and the damper's own dynamics); "
                    f"use dt <= {RK4_STABILITY_LIMIT / omega:.3g} s or the default step"
                )
    n, p = system.n, system.p
    forcing = None if road is None else road.displacement
    bps = () if road is None else road.breakpoints(duration)
    N_est = math.ceil(duration / dt)
    phi, x0, const = _history(system, history)
    compilable = const is not None and "damper" in system.metadata
    if path == "auto":
        path = "point" if system.point_rhs is not None else "array"
        if compilable and choose_compiled((N_est + 1) * n):
            path = "compiled"
    need = run_bytes(path, N_est, n, p)  # after the path is chosen: theirs differ 6-fold
    if need > MAX_RUN_BYTES:
        raise ValueError(
            f"this run needs about {need / 1e9:.2g} GB ({N_est:.3g} steps of a {n}-state "
            f"system); at most {MAX_RUN_BYTES / 1e9:.2g} GB: pass a larger dt or a shorter "
            "duration"
        )
    t, uniform, h, ws_a, wm_a, we_a = prepare_grid(forcing, 1, duration, dt, tau, bps)
    if path == "point" and system.point_rhs is None:
        raise ValueError("path 'point' needs the system's point_rhs")
    if path == "compiled" and not compilable:
        raise ValueError(
            "path 'compiled' needs a quarter car of nonlinear_quarter_car and a constant history"
        )
    if path == "compiled":
        from ._damper_kernel import pack, rk4_damper

        meta = system.metadata
        code, params = pack(meta["car"], meta["damper"], meta["delay_on"])
        N = t.size - 1
        Xa, Fsa, Fea = np.empty((N + 1, n)), np.empty((N, n)), np.empty((N, n))
        Ya, sumsq, peak = np.zeros((N + 1, system.p)), np.zeros(system.p), np.zeros(system.p)
        steps, diverged = rk4_damper(
            code, params, t, ws_a[:, 0].copy(), wm_a[:, 0].copy(), we_a[:, 0].copy(), tau,
            np.asarray(const, float), float(state_bound), Xa, Fsa, Fea, Ya, sumsq, peak,
        )  # fmt: skip
        steps = int(steps)
        X, Fs, Fe = Xa[: steps + 1], Fsa[:steps], Fea[:steps]
        rms = np.sqrt(sumsq / t[steps]) if steps else np.zeros(system.p)
        indices = (rms, peak, Ya[: steps + 1].T)
        return _finish(system, tau, duration, t, uniform, h, ws_a, wm_a, we_a, phi,
                       X, Fs, Fe, steps, bool(diverged), output_series, const, indices)  # fmt: skip
    if path == "point":
        f = system.point_rhs
    else:
        rhs = system.rhs

        def f(x, xd, w):
            return rhs(np.asarray(x, float), np.asarray(xd, float), np.asarray(w, float)).tolist()

    tl = t.tolist()
    X, Fs, Fe, steps, diverged = _integrate(
        f, n, tl, ws_a.tolist(), wm_a.tolist(), we_a.tolist(), tau, phi, x0, float(state_bound)
    )
    Xa = np.array(X[: steps + 1], dtype=float).reshape(-1, n)
    Fsa = np.array(Fs[:steps], dtype=float).reshape(-1, n)
    Fea = np.array(Fe[:steps], dtype=float).reshape(-1, n)
    return _finish(system, tau, duration, t, uniform, h, ws_a, wm_a, we_a, phi,
                   Xa, Fsa, Fea, steps, diverged, output_series, const)  # fmt: skip


def _finish(system, tau, duration, t, uniform, h, ws_a, wm_a, we_a, phi, Xa, Fsa, Fea, steps,
            diverged, output_series, const=None, indices=None):  # fmt: skip
    """The result of a run from its nodes: indices (unless the kernel gave them), series."""
    n, p = system.n, system.p
    if indices is None:
        indices = _indices(system, tau, t, Xa, Fsa, Fea, steps, phi, ws_a, wm_a, we_a, const)
    rms, peak, y_nodes = indices
    if output_series:
        idx = uniform[uniform <= steps]
        w_nodes = (
            np.concatenate([ws_a[:steps], we_a[steps - 1 : steps]])[:, 0] if steps else ws_a[:1, 0]
        )
        t_s, x_s, y_s, q_s = t[idx], Xa[idx].T, y_nodes[:, idx], w_nodes[idx]
    else:
        t_s, x_s, y_s, q_s = np.zeros(0), np.zeros((n, 0)), np.zeros((p, 0)), np.zeros(0)
    return NonlinearSimulation(
        t=t_s,
        states=x_s,
        outputs=y_s,
        output_names=system.output_names,
        state_names=system.state_names,
        rms={k: float(v) for k, v in zip(system.output_names, rms, strict=True)},
        peak={k: float(v) for k, v in zip(system.output_names, peak, strict=True)},
        diverged=bool(diverged),
        diverged_at=float(t[steps + 1]) if diverged else None,
        dt=float(h),
        delay=tau,
        duration=duration,
        steps=int(steps),
        road_displacement=q_s,
    )


def _indices(system, tau, t, X, Fs, Fe, steps, phi, ws, wm, we, const=None):
    """RMS and peak of each output (Simpson per step), and the outputs at the nodes (p, steps+1)."""
    p = system.p
    if steps == 0:
        y0 = system.outputs(
            X.T, _delayed_array(t[:1], tau, t, X, Fs, Fe, 0, phi, X.T, const), ws[:1].T
        )
        return np.zeros(p), np.zeros(p), y0
    t0, t1 = t[:steps], t[1 : steps + 1]
    h = t1 - t0
    xs, xe = X[:steps].T, X[1 : steps + 1].T
    xm = 0.5 * (xs + xe) + 0.125 * h * (Fs.T - Fe.T)  # the Hermite interpolant at the midpoint
    tm = t0 + 0.5 * h
    ys = system.outputs(
        xs, _delayed_array(t0, tau, t, X, Fs, Fe, steps, phi, xs, const), ws[:steps].T
    )
    ym = system.outputs(
        xm, _delayed_array(tm, tau, t, X, Fs, Fe, steps, phi, xm, const), wm[:steps].T
    )
    ye = system.outputs(
        xe, _delayed_array(t1, tau, t, X, Fs, Fe, steps, phi, xe, const), we[:steps].T
    )
    sumsq = np.sum(h / 6.0 * (ys**2 + 4.0 * ym**2 + ye**2), axis=1)
    peak = np.max(np.abs(np.concatenate([ys, ym, ye], axis=1)), axis=1)
    rms = np.sqrt(sumsq / t1[-1])
    y_nodes = np.concatenate([ys, ye[:, -1:]], axis=1)  # right limits; the last node the left
    return rms, peak, y_nodes


def simulate_damper(
    car,
    damper,
    tau: float,
    road: Road,
    duration: float,
    dt: float | None = None,
    *,
    delay_on: str = "force",
    history: History = None,
    output_series: bool = True,
    state_bound: float = DEFAULT_STATE_BOUND,
    path: Path = "auto",
):
    """The quarter car with a damper model over ``road``, as :func:`~delaysusp.simulation.simulate.simulate` reports it.

    :func:`~delaysusp.model.dampers.nonlinear_quarter_car` integrated by
    :func:`simulate_nonlinear`, returned as a
    :class:`~delaysusp.simulation.simulate.SimulationResult` (the same
    indices, comfort, tire-load ratios and series as the linear damper), with
    ``damper_force`` [N] added to ``rms``, ``peak`` and ``signals`` and the
    damper's internal states to ``signals``.

    Parameters
    ----------
    car : QuarterCar
    damper : Damper
    tau : float
        Delay [s], >= 0.
    road : Road
    duration : float
        [s], > 0.
    dt : float, optional
        Step [s]; default :func:`nonlinear_step`.
    delay_on : {"force", "command"}
        Where the delay acts (:mod:`delaysusp.model.dampers`).
    history, output_series, state_bound, path
        As :func:`simulate_nonlinear`.

    Returns
    -------
    SimulationResult
    """
    from ..model.dampers import nonlinear_quarter_car
    from .simulate import SimulationResult

    system = nonlinear_quarter_car(car, damper, delay_on=delay_on)
    run = simulate_nonlinear(
        system,
        tau,
        duration,
        road=road,
        dt=dt,
        history=history,
        output_series=output_series,
        state_bound=state_bound,
        path=path,
    )
    static = car.static_tire_load
    signals: dict[str, np.ndarray] = {}
    if output_series:
        signals = {name: run.outputs[k].copy() for k, name in enumerate(run.output_names)}
        signals["road_displacement"] = run.road_displacement.copy()
        for k, name in enumerate(run.state_names):
            signals[name] = run.states[k].copy()
    return SimulationResult(
        t=run.t,
        signals=signals,
        rms=dict(run.rms),
        peak=dict(run.peak),
        tire_load_ratio=run.rms["tire_load"] / static,
        tire_load_peak_ratio=run.peak["tire_load"] / static,
        diverged=run.diverged,
        diverged_at=run.diverged_at,
        dt=run.dt,
        tau=run.delay,
        duration=run.duration,
        car=car,
        road=road,
        steps=run.steps,
        tire_liftoff_ratio=(
            float(np.max(signals["tire_load"])) / static if output_series and run.t.size else None
        ),
    )
