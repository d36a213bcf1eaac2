"""Many simulations over one road, on all cores.

:func:`simulate_batch` runs many parameter sets (any model field and ``tau``).
Cases with the same delay share one node grid and road samples, so they are
advanced together by the batched kernel
(:func:`~delaysusp.simulation.integrate.integrate_batch`, run index
innermost, vectorised across runs); the kernel releases the GIL, and a
thread pool gives each core its share of the groups. Only the indices come
back unless series are asked for (then each case runs through
:func:`~delaysusp.simulation.simulate.simulate`, memory grows with steps x cases).
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from .._util.progress import ProgressCallback, track
from ..model.outputs import OUTPUT_NAMES
from ..model.quarter_car import QuarterCar, quarter_car_dde, quarter_car_matrices
from ..model.roads import Road
from . import _operator
from .integrate import (
    DEFAULT_STATE_BOUND,
    check_step,
    integrate_batch,
    largest_modulus,
    prepare_grid,
    step_for_mode,
)
from .simulate import SimulationResult, _validate, simulate

__all__ = ["BatchResult", "simulate_batch"]


@dataclass(frozen=True, eq=False)
class BatchResult:
    """Indices of many simulations, as arrays over the batch.

    Attributes
    ----------
    cars : list of QuarterCar
    tau : ndarray
        Delays [s].
    rms, peak : dict of str -> ndarray
        Per index, one value per case.
    tire_load_ratio : ndarray
    diverged : ndarray of bool
    diverged_at : ndarray
        [s], NaN where the run did not diverge.
    dt : float
        Step used per case [s] (one per delay).
    results : list of SimulationResult or None
        With series, when ``output_series`` was asked for.
    """

    cars: list[QuarterCar]
    tau: np.ndarray
    rms: dict[str, np.ndarray]
    peak: dict[str, np.ndarray]
    tire_load_ratio: np.ndarray
    diverged: np.ndarray
    diverged_at: np.ndarray
    dt: np.ndarray
    duration: float
    results: list[SimulationResult] | None = field(default=None, repr=False)

    def __repr__(self) -> str:
        return (
            f"BatchResult({len(self)} runs, tau {self.tau.min():g}..{self.tau.max():g} s, "
            f"{self.duration:g} s, {int(self.diverged.sum())} diverged)"
        )

    def __len__(self) -> int:
        return self.tau.size

    def to_dict(self) -> dict:
        """JSON-ready: one list per quantity (null where not diverged)."""
        return {
            "n": len(self),
            "dt_s": self.dt.tolist(),
            "duration_s": self.duration,
            "tau_s": self.tau.tolist(),
            "adjustable_damping": [c.adjustable_damping for c in self.cars],
            "rms": {k: v.tolist() for k, v in self.rms.items()},
            "peak": {k: v.tolist() for k, v in self.peak.items()},
            "tire_load_ratio": self.tire_load_ratio.tolist(),
            "diverged": self.diverged.tolist(),
            "diverged_at": [None if np.isnan(v) else float(v) for v in self.diverged_at],
        }


def simulate_batch(
    cars: QuarterCar | Sequence[QuarterCar],
    taus: float | Sequence[float],
    road: Road,
    duration: float,
    dt: float | None = None,
    *,
    history: Sequence[float] | None = None,
    output_series: bool = False,
    state_bound: float = DEFAULT_STATE_BOUND,
    workers: int | None = None,
    chunk: int = 512,
    progress: ProgressCallback | None = None,
) -> BatchResult:
    """Many simulations over one road, spread over all CPU cores.

    ``cars`` and ``taus`` broadcast against each other (one car and many
    delays, many cars and one delay, or two equal-length lists; build cars
    with e.g. ``[car.with_adjustable_damping(c) for c in crs]`` or
    ``dataclasses.replace``). Cases with the same delay share one step (the smallest
    default of their cars, or ``dt``) so the node grid and road samples are computed
    once per delay.

    Parameters
    ----------
    cars : QuarterCar or sequence of QuarterCar
    taus : float or sequence of float
        Delays [s].
    road : Road
    duration : float
        [s].
    dt : float, optional
        Step for every case [s] (default: per delay, see above).
    history, state_bound
        As in :func:`simulate`.
    output_series : bool
        Keep every case's series in ``results`` (memory grows with steps x cases).
    workers : int, optional
        Threads (default: ``os.cpu_count()``).
    chunk : int
        Cases per task: runs advanced together by one kernel call (same delay).
        10,000 quarter cars, 2 cores, load 1: 2.2-2.3 s wall with 512 or 1024,
        2.5-2.8 s with 128, 3.1-3.4 s with 64.
    progress : callable, optional
        ``progress(done, total)`` after each chunk of cases.

    Returns
    -------
    BatchResult
    """
    car_list = [cars] if isinstance(cars, QuarterCar) else list(cars)
    tau_arr = np.atleast_1d(np.asarray(taus, dtype=float))
    if len(car_list) == 0 or tau_arr.size == 0:
        raise ValueError("empty batch")
    size = max(len(car_list), tau_arr.size)
    if len(car_list) not in (1, size) or tau_arr.size not in (1, size):
        raise ValueError("cars and taus must have equal lengths or length 1")
    car_list = car_list * size if len(car_list) == 1 else car_list
    tau_arr = np.broadcast_to(tau_arr, (size,)).copy()
    for tau in tau_arr:
        _validate(tau, duration, dt)
    duration = float(duration)
    # the matrices of each distinct car, once (A, B, E, C, C_delayed, D)
    distinct = {id(c): c for c in car_list}
    mats = {key: quarter_car_matrices(car) for key, car in distinct.items()}
    # one step per delay (the smallest default over its cars): grid and road samples are
    # shared; the default step falls as the fastest mode grows, so the step of a delay is
    # that of its cars' fastest mode: one stacked eigenvalue solve of A and A + B
    # (fastest_mode) over the cars, not one per car
    dt_of: dict[float, float] = {}
    for tau in np.unique(tau_arr):
        if dt is not None:
            dt_of[float(tau)] = float(dt)
            continue
        keys = {id(car_list[i]) for i in np.flatnonzero(tau_arr == tau)}
        stacked = np.stack([M for k in keys for M in (mats[k][0], mats[k][0] + mats[k][1])])
        dt_of[float(tau)] = step_for_mode(
            largest_modulus(stacked), float(tau), road.max_frequency, duration
        )
    cache: dict = {}  # shared by the threads: closed loops and node grids

    rms = {k: np.zeros(size) for k in OUTPUT_NAMES}
    peak = {k: np.zeros(size) for k in OUTPUT_NAMES}
    ratio = np.zeros(size)
    diverged = np.zeros(size, dtype=bool)
    diverged_at = np.full(size, np.nan)
    results: list[SimulationResult | None] = [None] * size

    past = None if history is None else np.array(history, dtype=float).ravel()
    if past is not None and (past.shape != (4,) or not np.all(np.isfinite(past))):
        raise ValueError("history must be 4 finite numbers")
    if dt is not None:  # the steps simulate() would refuse
        for car in {id(c): c for c in car_list}.values():
            check_step(quarter_car_dde(car), float(dt))
    if output_series:

        def work(idx: np.ndarray) -> int:
            for i in idx:
                tau = float(tau_arr[i])
                r = simulate(
                    car_list[i], tau, road, duration, dt_of[tau], history=history,
                    state_bound=state_bound, output_series=True, cache=cache,
                )  # fmt: skip
                for name in OUTPUT_NAMES:
                    rms[name][i] = r.rms[name]
                    peak[name][i] = r.peak[name]
                ratio[i] = r.tire_load_ratio
                diverged[i] = r.diverged
                if r.diverged:
                    diverged_at[i] = r.diverged_at
                results[i] = r
            return idx.size

    else:

        def work(idx: np.ndarray) -> int:
            tau = float(tau_arr[idx[0]])
            key = ("grid", tau, dt_of[tau])
            if key not in cache:  # a race computes it twice, harmlessly
                cache[key] = prepare_grid(
                    road.displacement, 1, duration, dt_of[tau], tau, road.breakpoints(duration)
                )
            grid = cache[key]
            cars = [mats[id(car_list[i])] for i in idx]
            args = _operator.stack_linear(*(np.stack([c[a] for c in cars]) for a in range(6)))
            outputs = len(OUTPUT_NAMES)
            phi = np.zeros((4, idx.size))
            if history is not None:
                phi[:] = past[:, None]
            run = integrate_batch(
                None, np.array([tau]), grid, phi, state_bound, states=False, stacked=(args, outputs)
            )
            t = grid[0]
            t_end = t[run.steps]
            for col, i in enumerate(idx):
                te = t_end[col]
                for k, name in enumerate(OUTPUT_NAMES):
                    rms[name][i] = math.sqrt(run.integral_y2[k, col] / te) if te > 0 else 0.0
                    peak[name][i] = run.peak[k, col]
                ratio[i] = rms["tire_load"][i] / car_list[i].static_tire_load
                diverged[i] = run.diverged[col]
                if run.diverged[col]:
                    diverged_at[i] = t[run.steps[col] + 1]
            return idx.size

    # tasks: the cases of one delay, in pieces of at most `chunk` (one kernel call each)
    order = np.argsort(tau_arr, kind="stable")
    tasks = [
        piece
        for group in np.split(order, np.flatnonzero(np.diff(tau_arr[order])) + 1)
        for piece in np.array_split(group, math.ceil(group.size / chunk))
    ]
    nworkers = workers or os.cpu_count() or 1
    if nworkers == 1 or len(tasks) == 1:
        for idx in track(tasks, progress):
            work(idx)
    else:
        with ThreadPoolExecutor(max_workers=nworkers) as pool:
            futures = [pool.submit(work, idx) for idx in tasks]
            for fut in track(futures, progress):
                fut.result()
    return BatchResult(
        cars=car_list,
        tau=tau_arr,
        rms=rms,
        peak=peak,
        tire_load_ratio=ratio,
        diverged=diverged,
        diverged_at=diverged_at,
        dt=np.array([dt_of[float(tau)] for tau in tau_arr]),
        duration=duration,
        results=results if output_series else None,
    )
