"""Time-domain simulation of the delayed quarter car over a road: one case.

:func:`simulate` is the one entry for a case: it integrates eq. (1) of [1]_
(:func:`~delaysusp.model.control_laws.closed_loop` and
:func:`~delaysusp.simulation.integrate.integrate_dde`), with the car's own
delayed damper or a control law of :mod:`delaysusp.model.control_laws` in its
place, over a road from :mod:`delaysusp.model.roads`, and returns the section-4
performance indices (RMS and peak of body acceleration, suspension travel and
dynamic tire load), the ISO 2631-1 W_k comfort and the series. Sweeps, the
control comparison, design and the CLI all call it; many cases at once:
:func:`delaysusp.simulation.batch.simulate_batch`; any other
:class:`~delaysusp.model.dde.LinearDDE` (several delays, user outputs):
:func:`delaysusp.simulation.system.simulate_system`.

The default step (:func:`~delaysusp.simulation.integrate.default_step`) comes from the
fastest mode and ``tau``; results are then within 1e-4 (relative) of a
converged reference, which the tests check against an independent
``solve_ivp`` method-of-steps solution.

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from ..model.outputs import OUTPUT_NAMES, OUTPUT_UNITS, STATE_NAMES
from ..model.quarter_car import QuarterCar, quarter_car_dde
from ..model.roads import Road
from .integrate import (
    DEFAULT_STATE_BOUND,
    Method,
    check_step,
    default_step,
    integrate_dde,
    prepare_grid,
)
from .system import uniform_samples

if TYPE_CHECKING:
    from ..model.control_laws import ControlLaw

__all__ = [
    "SimulationResult",
    "simulate",
    "step_for",
    "INDEX_COLUMNS",
    "INDEX_UNITS",
]

#: Keys of :meth:`SimulationResult.indices`, in order (the sweep CSV columns after the axes).
INDEX_COLUMNS = (
    "rms_body_acceleration",
    "rms_suspension_travel",
    "rms_tire_load",
    "diverged",
    "peak_body_acceleration",
    "peak_suspension_travel",
    "peak_tire_load",
    "diverged_at",
    "weighted_rms_body_acceleration",
    "tire_load_ratio",
    "tire_load_peak_ratio",
    "dt",
)
#: Unit of each of :data:`INDEX_COLUMNS` (also in the sweep's ``.meta.json`` sidecar).
INDEX_UNITS = {
    "rms_body_acceleration": "m/s^2",
    "rms_suspension_travel": "m",
    "rms_tire_load": "N",
    "diverged": "0/1",
    "peak_body_acceleration": "m/s^2",
    "peak_suspension_travel": "m",
    "peak_tire_load": "N",
    "diverged_at": "s (empty: did not diverge)",
    "weighted_rms_body_acceleration": "m/s^2 (ISO 2631-1 W_k)",
    "tire_load_ratio": "1 (RMS dynamic / static load)",
    "tire_load_peak_ratio": "1 (peak dynamic / static load)",
    "dt": "s",
}


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """One simulation: series, indices and how it ended.

    Attributes
    ----------
    t : ndarray
        Uniform sample times ``k dt`` [s] up to the end of the valid solution
        (empty when series were not kept).
    signals : dict of str -> ndarray
        ``body_acceleration`` [m/s^2], ``suspension_travel`` [m], ``tire_load``
        (dynamic, ``k1 (z1 - q)``) [N], ``road_displacement`` [m] and the states
        ``z1``, ``z2`` [m], ``z1_dot``, ``z2_dot`` [m/s] at ``t``.
    rms, peak : dict of str -> float
        RMS ``sqrt((1/T) int_0^T y^2 dt)`` and ``max |y|`` of the three indices
        over the simulated window (up to ``diverged_at`` if it diverged).
    tire_load_ratio : float
        RMS dynamic tire load over the static load ``(m1 + m2) g`` (road holding).
    tire_load_peak_ratio : float
        Peak ``|k1 (z1 - q)|`` over the static load (compression or unloading).
    tire_liftoff_ratio : float or None
        Largest *unloading* ``max k1 (z1 - q)`` over the static load: > 1 means
        the wheel leaves the road (the linear model ignores it). From the
        series; ``None`` when series were not kept.
    diverged : bool
        The state became non-finite or exceeded ``state_bound``.
    diverged_at : float or None
        When [s].
    dt : float
        Uniform step used [s].
    tau : float
        Delay [s].
    duration : float
        Requested duration [s].
    car : QuarterCar
    road : Road
    law : ControlLaw or None
        The law in place of the car's delayed damper (``None``: the car's ``c_r``).
    steps : int
        RK4 steps taken.
    """

    t: np.ndarray
    signals: dict[str, np.ndarray]
    rms: dict[str, float]
    peak: dict[str, float]
    tire_load_ratio: float
    tire_load_peak_ratio: float
    diverged: bool
    diverged_at: float | None
    dt: float
    tau: float
    duration: float
    car: QuarterCar | None = None
    road: Road | None = None
    steps: int = 0
    tire_liftoff_ratio: float | None = None
    law: ControlLaw | None = None

    def __repr__(self) -> str:
        status = f"diverged at {self.diverged_at:.4g} s" if self.diverged else "ok"
        damper = "c_r" if self.law is None else self.law.name
        return (
            f"SimulationResult(tau={self.tau:g} s, {damper}, {self.duration:g} s, dt={self.dt:.3g} s, "
            f"RMS z2''={self.rms['body_acceleration']:.4g} m/s^2, {status})"
        )

    @cached_property
    def weighted_rms(self) -> float | None:
        """ISO 2631-1 W_k weighted RMS body acceleration ``a_w`` [m/s^2] (``None`` without series)."""
        from ..signals.comfort import weighted_rms_fast

        acc = self.signals.get("body_acceleration")
        if acc is None or acc.size < 2:
            return None
        return weighted_rms_fast(acc, self.dt)

    def indices(self) -> dict[str, float | bool | None]:
        """The values of :data:`INDEX_COLUMNS` (RMS, peaks, comfort, ratios, step)."""
        weighted = self.weighted_rms
        return {
            "rms_body_acceleration": self.rms["body_acceleration"],
            "rms_suspension_travel": self.rms["suspension_travel"],
            "rms_tire_load": self.rms["tire_load"],
            "diverged": bool(self.diverged),
            "peak_body_acceleration": self.peak["body_acceleration"],
            "peak_suspension_travel": self.peak["suspension_travel"],
            "peak_tire_load": self.peak["tire_load"],
            "diverged_at": self.diverged_at,
            "weighted_rms_body_acceleration": math.nan if weighted is None else weighted,
            "tire_load_ratio": self.tire_load_ratio,
            "tire_load_peak_ratio": self.tire_load_peak_ratio,
            "dt": self.dt,
        }

    def plot(self, **kwargs):
        """Figure of the three outputs against time (:func:`delaysusp.plotting.timeseries.plot_time_series`)."""
        from ..plotting.timeseries import plot_time_series

        fig, _ = plot_time_series([self], **kwargs)
        return fig

    @property
    def t_end(self) -> float:
        """End of the valid solution [s]."""
        return self.diverged_at if self.diverged_at is not None else self.duration

    def to_dict(self, series: bool = False) -> dict:
        """JSON-ready summary; ``series=True`` adds the sampled signals."""
        out = {
            "tau_s": self.tau,
            "duration_s": self.duration,
            "dt_s": self.dt,
            "steps": self.steps,
            "rms": dict(self.rms),
            "peak": dict(self.peak),
            "tire_load_ratio": self.tire_load_ratio,
            "tire_load_peak_ratio": self.tire_load_peak_ratio,
            "tire_liftoff_ratio": self.tire_liftoff_ratio,
            "diverged": self.diverged,
            "diverged_at": self.diverged_at,
            "units": dict(OUTPUT_UNITS),
        }
        if self.car is not None:
            out["model"] = self.car.to_dict()
        if self.road is not None:
            out["road"] = self.road.to_dict()
        if series:
            out["t"] = self.t.tolist()
            out["signals"] = {k: v.tolist() for k, v in self.signals.items()}
        return out


def _validate(tau: float, duration: float, dt: float | None) -> tuple[float, float]:
    tau = float(tau)
    duration = float(duration)
    if not (math.isfinite(tau) and tau >= 0):
        raise ValueError(f"tau must be finite and >= 0 [s], got {tau!r}")
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be finite and > 0 [s], got {duration!r}")
    if dt is not None and not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be finite and > 0 [s], got {dt!r}")
    return tau, duration


def _result(car, road, tau, duration, traj, output_series, law, grid) -> SimulationResult:
    names = OUTPUT_NAMES
    rms_v = traj.rms
    static = car.static_tire_load
    if output_series:
        t, x, y, w = uniform_samples(traj, grid)
        signals = {name: y[:, k].copy() for k, name in enumerate(names)}
        signals["road_displacement"] = w[:, 0].copy()
        for k, name in enumerate(STATE_NAMES):
            signals[name] = x[:, k].copy()
    else:
        t, signals = np.zeros(0), {}
    return SimulationResult(
        t=t,
        signals=signals,
        rms={name: float(rms_v[k]) for k, name in enumerate(names)},
        peak={name: float(traj.peak[k]) for k, name in enumerate(names)},
        tire_load_ratio=float(rms_v[2]) / static,
        tire_load_peak_ratio=float(traj.peak[2]) / static,
        diverged=traj.diverged,
        diverged_at=traj.diverged_at,
        dt=traj.h,
        tau=tau,
        duration=duration,
        car=car,
        road=road,
        steps=traj.steps,
        tire_liftoff_ratio=(
            float(np.max(signals["tire_load"])) / static if output_series and t.size else None
        ),
        law=law,
    )


def step_for(
    car: QuarterCar, law: ControlLaw | None, tau: float, max_frequency: float, duration: float
) -> float:
    """Default RK4 step [s] of :func:`simulate` (:func:`~delaysusp.simulation.integrate.default_step`).

    From the modes of the linear closed loop: the car itself, or for a law
    the ideal linear law that bounds its modes (:meth:`ControlLaw.stiffest`).
    """
    dde = quarter_car_dde(car) if law is None else law.stiffest().linear_dde(car)
    return default_step(dde, tau, max_frequency, duration)


def simulate(
    car: QuarterCar,
    tau: float,
    road: Road,
    duration: float,
    dt: float | None = None,
    *,
    law: ControlLaw | None = None,
    history: Sequence[float] | None = None,
    output_series: bool = True,
    state_bound: float = DEFAULT_STATE_BOUND,
    method: Method = "auto",
    cache: dict | None = None,
) -> SimulationResult:
    """Simulate the delayed quarter car, eq. (1) of [1]_, over ``road`` for ``duration``.

    Parameters
    ----------
    car : QuarterCar
        Parameters [SI].
    tau : float
        Damper force delay [s], >= 0.
    road : Road
        Road input (e.g. :class:`~delaysusp.model.roads.SpeedBump`).
    duration : float
        Simulated time [s], > 0.
    dt : float, optional
        Step [s]; default from the fastest mode and ``tau`` (:func:`step_for`). A step
        beyond RK4's stability limit for the fastest mode is refused
        (:func:`~delaysusp.simulation.integrate.check_step`).
    law : ControlLaw, optional
        A control law acting through the delayed damper in place of the car's
        ``c_r`` (:func:`~delaysusp.model.control_laws.closed_loop`); ``None``:
        the paper's damper ``c_r (z2' - z1')(t - tau)``.
    history : array_like of 4 floats, optional
        Constant past state ``(z1, z2, z1', z2')`` for ``t <= 0`` [m, m, m/s, m/s]; zero by default.
    output_series : bool
        Keep the sampled signals (``False``: indices only, less memory, no ``weighted_rms``).
    state_bound : float
        Divergence threshold on any state [m or m/s].
    method : {"auto", "compiled", "python", "reference"}
        Path of :func:`~delaysusp.simulation.integrate.integrate_dde`; ``"auto"``
        (default) runs short single cases uncompiled and the rest on the numba kernel.
    cache : dict, optional
        Reused across calls with the same road and duration (sweeps): keeps the
        closed loops, steps and node grids already built.

    Returns
    -------
    SimulationResult
    """
    tau, duration = _validate(tau, duration, dt)
    cache = {} if cache is None else cache
    if law is None:  # the car's own c_r: closed_loop's law-free case, without its 8 ms import
        key = ("linear part", car)
        if key not in cache:
            cache[key] = quarter_car_dde(car)
        dde, force_law = cache[key], None
    else:
        from ..model.control_laws import closed_loop

        dde, force_law = closed_loop(car, law, cache=cache)
    if dt is None:
        step_key = ("step", car, None if law is None else law.stiffest(), tau)
        if step_key not in cache:
            cache[step_key] = step_for(car, law, tau, road.max_frequency, duration)
        dt = cache[step_key]
    else:
        check_key = ("checked", car, None if law is None else law.stiffest(), float(dt))
        if check_key not in cache:
            check_step(dde if law is None else law.stiffest().linear_dde(car), dt)
            cache[check_key] = True
    grid_key = ("grid", tau, float(dt))
    if grid_key not in cache:
        bps = road.breakpoints(duration)
        cache[grid_key] = prepare_grid(road.displacement, 1, duration, dt, tau, bps)
    traj = integrate_dde(
        dde,
        tau,
        road.displacement,
        duration,
        dt,
        history=history,
        force_law=force_law,
        state_bound=state_bound,
        store=output_series,
        method=method,
        grid=cache[grid_key],
    )
    return _result(car, road, tau, duration, traj, output_series, law, cache[grid_key])
