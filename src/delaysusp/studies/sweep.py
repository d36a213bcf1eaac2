"""Grid sweeps of simulations over any two parameters, locally or on a Dask cluster, with resume.

A :class:`SweepSpec` is two :class:`~delaysusp.model.axes.Axis` (``tau``, a
:class:`~delaysusp.model.quarter_car.QuarterCar` field, or a control-law parameter of
:mod:`delaysusp.model.control_laws`: ``gain``, ``csky``, ``cgnd``, ``alpha``, ``cmin``,
``cmax``; ``cr`` is the constant law's gain), a car, a control law, a road
and a duration. Every grid point is one simulation
(:func:`evaluate_case`: :func:`~delaysusp.simulation.simulate.simulate` with
the law, at its default step), reduced to the indices of :data:`INDEX_COLUMNS`.
The CSV rows, the sidecar and resume are :mod:`delaysusp.studies.sweep_io`.

Vehicle models
--------------
With a :class:`~delaysusp.studies.vehicle_control.VehiclePlant` in place of
the car, a point is a ride of the vehicle (:mod:`delaysusp.studies.vehicle_sweep`:
its axes, its law on every delayed damper, its indices named by output, and
the byte budget of its rides, checked at the grid's corners before the sweep starts).

Executors
---------
``"local"``
    A thread pool over all cores (the compiled kernel releases the GIL).
``"dask"``
    The same chunks as tasks on a ``distributed`` cluster: an existing one
    (``scheduler="tcp://HOST:PORT"``) or a :class:`distributed.LocalCluster`.
    Results are identical to the local run (same function, same inputs).

Output and resume
-----------------
Rows are appended to the CSV as chunks finish, each row by one
``os.write`` of a complete line on an ``O_APPEND`` descriptor, so a killed
sweep (even ``kill -9``) leaves only complete rows, plus at most a partial
last line if the kill hit inside the system call. ``fsync`` runs at most
once a second and at the end (bounding what an OS crash could lose).
``resume=True`` drops a trailing partial line, reads the finished points
(matched by their exact axis values), checks the sidecar ``FILE.meta.json``
against the spec, and computes only the rest: no duplicates, no recomputation.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

import numpy as np

from .._util.progress import ProgressCallback
from ..model.axes import CONTROL_PARAMETER_UNITS, Axis
from ..model.control_laws import ConstantDamping, ControlLaw
from ..model.quarter_car import QuarterCar
from ..model.roads import Road
from ..simulation.integrate import DEFAULT_STATE_BOUND, MAX_STATE_BOUND
from ..simulation.simulate import INDEX_COLUMNS, INDEX_UNITS, simulate
from . import vehicle_sweep
from .sweep_io import format_row, open_rows, read_rows
from .vehicle_control import VehiclePlant

__all__ = [
    "INDEX_COLUMNS",
    "INDEX_UNITS",
    "SweepSpec",
    "SweepResult",
    "evaluate_case",
    "run_chunk",
    "run_sweep",
    "read_sweep",
    "Executor",
    "MAX_SWEEP_POINTS",
]

Executor = Literal["local", "dask"]

#: Largest grid of one sweep: about 40 min of 5-s runs at 400 simulations/s on 2 cores,
#: and ~0.3 GB for the finished values and the resume index.
MAX_SWEEP_POINTS = 1_000_000


# ---------------------------------------------------------------------------
# one grid point


def evaluate_case(
    car: QuarterCar,
    law: ControlLaw,
    tau: float,
    road: Road,
    duration: float,
    dt: float | None = None,
    *,
    state_bound: float = DEFAULT_STATE_BOUND,
    cache: dict | None = None,
) -> dict[str, float]:
    """Simulate one grid point and return the values of :data:`INDEX_COLUMNS`.

    :func:`~delaysusp.simulation.simulate.simulate` with ``law`` in place of
    the car's delayed damper, reduced by
    :meth:`~delaysusp.simulation.simulate.SimulationResult.indices`.

    Parameters
    ----------
    car : QuarterCar
        Parameters [SI]; the law acts in place of its ``c_r``.
    law : ControlLaw
        Law through the delayed damper.
    tau : float
        Delay [s].
    road : Road
    duration : float
        [s].
    dt : float, optional
        Step [s] (default :func:`~delaysusp.simulation.simulate.step_for`).
    state_bound : float
        Divergence threshold [m, m/s].
    cache : dict, optional
        Closed loops and node grids reused within a chunk (see ``simulate``).

    A :class:`~delaysusp.studies.vehicle_control.VehiclePlant` as ``car``:
    ``tau`` is a number (every delay) or ``{name: delay}``, the law acts on
    every delayed damper (``None``: the model's own) and the values are
    :func:`~delaysusp.studies.vehicle_control.ride_indices`.
    """
    if isinstance(car, VehiclePlant):
        delays = tau if isinstance(tau, dict) else car.delays(float(tau))
        return vehicle_sweep.evaluate_vehicle_case(
            car, law, delays, road, duration, dt, state_bound=state_bound
        )
    result = simulate(
        car, float(tau), road, duration, dt, law=law, state_bound=state_bound, cache=cache
    )
    return result.indices()


# ---------------------------------------------------------------------------
# the spec


def _apply(parameter: str, value: float, car: QuarterCar, law: ControlLaw, tau: float):
    """Put one axis value into (car, law, tau)."""
    if parameter == "tau":
        return car, law, float(value)
    if parameter == "adjustable_damping":
        if not isinstance(law, ConstantDamping):
            raise ValueError(f"axis cr applies to the constant law only, not {law.name}")
        return car, law.with_gain(value), tau
    if parameter in CONTROL_PARAMETER_UNITS:
        return car, law.with_parameter(parameter, value), tau
    return replace(car, **{parameter: float(value)}), law, tau


@dataclass(frozen=True, eq=False)
class SweepSpec:
    """A two-axis grid of simulations.

    Parameters
    ----------
    x, y : Axis
        The axes (:func:`~delaysusp.model.axes.parse_axis` with ``control=True``);
        point ``k = i * len(y) + j`` has ``x.values[i]``, ``y.values[j]``.
    car : QuarterCar
        Values of the car parameters not on an axis [SI].
    law : ControlLaw
        Control law (parameters not on an axis).
    road : Road
    duration : float
        Simulated time [s].
    tau : float
        Delay [s] when neither axis is ``tau``.
    delays : dict of str to float, optional
        A vehicle's delays not on an axis [s] by name (default: ``tau`` for each).
    dt : float, optional
        Fixed step [s]; default per point (:func:`~delaysusp.simulation.simulate.step_for`).
    state_bound : float
        Divergence threshold [m, m/s].
    """

    x: Axis
    y: Axis
    car: QuarterCar | VehiclePlant
    law: ControlLaw | dict | None
    road: Road
    duration: float
    tau: float = 0.0
    dt: float | None = None
    state_bound: float = DEFAULT_STATE_BOUND
    delays: dict | None = None

    def __post_init__(self) -> None:
        if self.x.count * self.y.count > MAX_SWEEP_POINTS:
            raise ValueError(
                f"the sweep has {self.x.count} x {self.y.count} = "
                f"{self.x.count * self.y.count:.3g} points; at most {MAX_SWEEP_POINTS:.0e} "
                "(use fewer points per axis, or split the grid into several sweeps)"
            )
        two_delays = (
            self.is_vehicle
            and self.x.parameter == self.y.parameter == "tau"
            and "tau" not in (self.x.name, self.y.name)
        )  # tau_front x tau_rear: two delays of a vehicle
        if self.x.parameter == self.y.parameter and not two_delays:
            raise ValueError(f"both axes are {self.x.parameter}; choose two different parameters")
        if self.x.name == self.y.name:
            raise ValueError(f"both axes are named {self.x.name!r}")
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"duration must be finite and > 0 [s], got {self.duration!r}")
        if not (math.isfinite(self.tau) and self.tau >= 0):
            raise ValueError(f"tau must be finite and >= 0 [s], got {self.tau!r}")
        if self.dt is not None and not (math.isfinite(self.dt) and self.dt > 0):
            raise ValueError(f"dt must be finite and > 0 [s], got {self.dt!r}")
        if not (math.isfinite(self.state_bound) and 0 < self.state_bound <= MAX_STATE_BOUND):
            raise ValueError(
                f"state_bound must be in (0, {MAX_STATE_BOUND:g}], got {self.state_bound!r}"
            )
        # every corner must build (bad parameter for the law, alpha > 1, c_max < c_min, ...)
        corners = [
            self._case(xv, yv)
            for xv in (self.x.start, self.x.stop)
            for yv in (self.y.start, self.y.stop)
        ]
        if self.is_vehicle:  # and its rides fit the byte budget
            vehicle_sweep.check_ride_sizes(corners, self.road, self.duration, self.dt)

    @property
    def shape(self) -> tuple[int, int]:
        """``(len(x), len(y))``."""
        return (self.x.count, self.y.count)

    @property
    def size(self) -> int:
        """Number of grid points."""
        return self.x.count * self.y.count

    @property
    def is_vehicle(self) -> bool:
        """The points are rides of a vehicle model (not the quarter car)."""
        return isinstance(self.car, VehiclePlant)

    @property
    def index_columns(self) -> tuple[str, ...]:
        """The indices of each point: :data:`INDEX_COLUMNS`, or the vehicle's by output."""
        if self.is_vehicle:
            return vehicle_sweep.vehicle_index_columns(self.car)
        return tuple(INDEX_COLUMNS)

    @property
    def index_units(self) -> dict[str, str]:
        """Unit of each index column."""
        if self.is_vehicle:
            return vehicle_sweep.vehicle_index_units(self.car)
        return dict(INDEX_UNITS)

    @property
    def columns(self) -> list[str]:
        """CSV header: axis names, then :attr:`index_columns`."""
        return [self.x.name, self.y.name, *self.index_columns]

    def point(self, k: int) -> tuple[float, float]:
        """Axis values of point ``k``."""
        i, j = divmod(int(k), self.y.count)
        return float(self.x.values[i]), float(self.y.values[j])

    def _case(self, xv: float, yv: float):
        if self.is_vehicle:
            delays = self.car.delays(self.tau, self.delays)
            case = vehicle_sweep.apply_vehicle_axis(self.x, xv, self.car, self.law, delays)
            return vehicle_sweep.apply_vehicle_axis(self.y, yv, *case)
        car, law, tau = _apply(self.x.parameter, xv, self.car, self.law, self.tau)
        return _apply(self.y.parameter, yv, car, law, tau)

    def case(self, k: int) -> tuple[QuarterCar, ControlLaw, float]:
        """``(car, law, tau)`` of point ``k``."""
        return self._case(*self.point(k))

    def to_dict(self) -> dict:
        """JSON-ready description (also the resume check)."""
        if self.is_vehicle:
            law = vehicle_sweep.vehicle_law_dict(self.law)
        else:
            law = self.law.to_dict()
        out = {
            "x": self.x.to_dict(),
            "y": self.y.to_dict(),
            "model": self.car.to_dict(),
            "law": law,
            "road": self.road.to_dict(),
            "duration_s": self.duration,
            "tau_s": self.tau,
            "dt_s": self.dt,
            "state_bound": self.state_bound,
            "columns": self.columns,
            "units": self.index_units,
        }
        if self.is_vehicle:
            out["delays_s"] = self.car.delays(self.tau, self.delays)
        return out


def run_chunk(spec: SweepSpec, ks: Sequence[int]) -> list[tuple[int, dict[str, float]]]:
    """Evaluate the points ``ks`` of ``spec`` (the task of both executors)."""
    cache: dict = {}
    out = []
    for k in ks:
        car, law, tau = spec.case(k)
        values = evaluate_case(
            car, law, tau, spec.road, spec.duration, spec.dt, state_bound=spec.state_bound,
            cache=cache,
        )  # fmt: skip
        out.append((int(k), values))
    return out


# ---------------------------------------------------------------------------
# results


@dataclass
class SweepResult:
    """Values of a finished (or partly finished) sweep on its grid.

    Attributes
    ----------
    spec : SweepSpec
    values : dict of str -> ndarray, shape (len(x), len(y))
        Every column of :data:`INDEX_COLUMNS` (NaN where not computed;
        ``diverged`` as float 0/1, ``diverged_at`` NaN where it did not diverge).
    computed : int
        Points simulated in this run.
    reused : int
        Points read back from the file (resume).
    elapsed : float
        Wall time of this run [s].
    executor : str
    workers : int
    path : str or None
    """

    spec: SweepSpec
    values: dict[str, np.ndarray]
    computed: int
    reused: int
    elapsed: float
    executor: str = "local"
    workers: int = 1
    path: str | None = None
    notes: list[str] = field(default_factory=list)

    def __repr__(self) -> str:
        spec = self.spec
        return (
            f"SweepResult({spec.x.name} x {spec.y.name}: {spec.size} points, "
            f"{self.computed} computed, {self.reused} reused, "
            f"{'complete' if self.complete else 'incomplete'})"
        )

    @property
    def complete(self) -> bool:
        """Every point has a value."""
        return bool(np.all(np.isfinite(self.values["dt"])))

    @property
    def simulations_per_second(self) -> float:
        """Points computed in this run per wall second."""
        return self.computed / self.elapsed if self.elapsed > 0 else math.nan

    def to_dict(self) -> dict:
        return {
            "spec": self.spec.to_dict(),
            "points": self.spec.size,
            "computed": self.computed,
            "reused": self.reused,
            "elapsed_s": self.elapsed,
            "simulations_per_second": self.simulations_per_second,
            "executor": self.executor,
            "workers": self.workers,
            "path": self.path,
            "complete": self.complete,
            "diverged": int(np.nansum(self.values["diverged"])),
            "notes": list(self.notes),
        }


def _to_arrays(spec: SweepSpec, rows: dict[int, dict]) -> dict[str, np.ndarray]:
    out = {c: np.full(spec.shape, np.nan) for c in spec.index_columns}
    for k, v in rows.items():
        i, j = divmod(k, spec.y.count)
        for c in spec.index_columns:
            val = v[c]
            out[c][i, j] = math.nan if val is None else float(val)
    return out


def read_sweep(path: str | Path, spec: SweepSpec) -> SweepResult:
    """Read a sweep CSV written by :func:`run_sweep` onto ``spec``'s grid (no repair)."""
    path = Path(path)
    rows = read_rows(path, spec, repair=False)
    return SweepResult(spec, _to_arrays(spec, rows), 0, len(rows), 0.0, path=str(path))


# ---------------------------------------------------------------------------
# running


def _chunks(ks: list[int], size: int) -> list[list[int]]:
    return [ks[i : i + size] for i in range(0, len(ks), size)]


def _local(spec, chunks, workers) -> Iterable[list]:
    from concurrent.futures import ThreadPoolExecutor, as_completed

    if workers == 1:
        for c in chunks:
            yield run_chunk(spec, c)
        return
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(run_chunk, spec, c) for c in chunks]
        try:
            for fut in as_completed(futures):
                yield fut.result()
        finally:
            for fut in futures:
                fut.cancel()


def _dask_client(workers, scheduler):
    """Connect to ``scheduler`` or start a LocalCluster: ``(client, cluster or None)``."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - exercised without the extra
        raise ImportError(
            "the dask executor needs the optional extra: pip install 'delaysusp[dask]'"
        ) from None
    if scheduler:
        return Client(scheduler), None
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
    )
    return Client(cluster), cluster


def _dask(spec, chunks, client) -> Iterable[list]:
    from distributed import as_completed

    remote_spec = client.scatter(spec, broadcast=True)
    futures = client.map(run_chunk, [remote_spec] * len(chunks), chunks, pure=False)
    for _fut, rows in as_completed(futures, with_results=True):
        yield rows


def run_sweep(
    spec: SweepSpec,
    out: str | Path | None = None,
    *,
    executor: Executor = "local",
    workers: int | None = None,
    scheduler: str | None = None,
    chunk: int | None = None,
    resume: bool = False,
    overwrite: bool = False,
    progress: ProgressCallback | None = None,
    on_rows: Callable[[int], None] | None = None,
) -> SweepResult:
    """Run every (remaining) grid point of ``spec``, appending rows to ``out`` as they finish.

    Parameters
    ----------
    spec : SweepSpec
    out : path, optional
        CSV file (rows in completion order; :func:`read_sweep` puts them on the grid).
    executor : {"local", "dask"}
        Thread pool on this machine, or a Dask cluster.
    workers : int, optional
        Threads (local) or LocalCluster worker processes (dask); default all cores.
    scheduler : str, optional
        ``tcp://HOST:PORT`` of an existing Dask scheduler (dask executor only).
    chunk : int, optional
        Points per task (default: about 8 tasks per worker, at most 64 points).
    resume : bool
        Continue ``out``: keep its finished points, compute the rest.
    overwrite : bool
        Start ``out`` afresh if it exists.
    progress : callable, optional
        ``progress(done, total)`` as points finish (``done`` counts resumed points).
    on_rows : callable, optional
        Called with the number of rows written so far after each chunk (tests, GUIs).

    Returns
    -------
    SweepResult

    Raises
    ------
    FileExistsError
        ``out`` exists and neither ``resume`` nor ``overwrite`` is set.
    ValueError
        ``resume`` on a file of another sweep.
    """
    if executor not in ("local", "dask"):
        raise ValueError(f"executor must be 'local' or 'dask', got {executor!r}")
    if scheduler and executor != "dask":
        raise ValueError("scheduler needs executor='dask'")
    if resume and overwrite:
        raise ValueError("choose resume or overwrite, not both")
    nworkers = int(workers or os.cpu_count() or 1)
    if nworkers < 1:
        raise ValueError(f"workers must be >= 1, got {workers!r}")
    t0 = time.perf_counter()
    # Connect before touching the output: a bad scheduler must not cost finished rows.
    client = cluster = None
    if executor == "dask":
        client, cluster = _dask_client(nworkers, scheduler)
    try:
        return _run_sweep(
            spec,
            path=Path(out) if out is not None else None,
            executor=executor,
            nworkers=nworkers,
            client=client,
            chunk=chunk,
            resume=resume,
            overwrite=overwrite,
            progress=progress,
            on_rows=on_rows,
            t0=t0,
        )
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _run_sweep(
    spec, *, path, executor, nworkers, client, chunk, resume, overwrite, progress, on_rows, t0
) -> SweepResult:
    done: dict[int, dict] = {}
    writer = None
    notes: list[str] = []
    if path is not None:
        done, writer, notes = open_rows(path, spec, resume=resume, overwrite=overwrite)
    pending = [k for k in range(spec.size) if k not in done]
    if chunk is None:
        chunk = max(1, min(64, math.ceil(len(pending) / (8 * nworkers)))) if pending else 1
    chunks = _chunks(pending, int(chunk))
    rows = dict(done)
    if progress is not None:
        progress(len(done), spec.size)
    try:
        if pending:
            stream = (
                _local(spec, chunks, nworkers)
                if executor == "local"
                else _dask(spec, chunks, client)
            )
            for result in stream:
                for k, values in result:
                    if writer is not None:
                        writer.write(format_row(spec, k, values))
                    rows[k] = values
                if progress is not None:
                    progress(len(rows), spec.size)
                if on_rows is not None:
                    on_rows(len(rows))
    finally:
        if writer is not None:
            writer.close()
    return SweepResult(
        spec=spec,
        values=_to_arrays(spec, rows),
        computed=len(rows) - len(done),
        reused=len(done),
        elapsed=time.perf_counter() - t0,
        executor=executor,
        workers=nworkers,
        path=str(path) if path is not None else None,
        notes=notes,
    )
