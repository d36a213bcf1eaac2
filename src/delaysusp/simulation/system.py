"""Time-domain simulation of any linear delay system over a road: one case.

:func:`simulate_system` integrates a :class:`~delaysusp.model.dde.LinearDDE`
with any number of named delays (``x' = A x + sum_k B_k x(t - tau_k) + E w``,
``y = C x + sum_k C_k x(t - tau_k) + D w``) over a road of
:mod:`delaysusp.model.roads` and returns the RMS and peak of every output,
whether and when it diverged, and the series. It is the user-model
counterpart of :func:`~delaysusp.simulation.simulate.simulate` (the quarter
car with its named indices, comfort and tire-load ratios); both run
:func:`~delaysusp.simulation.integrate.integrate_dde`, so the quarter car's
:func:`~delaysusp.model.quarter_car.quarter_car_dde` gives the same RMS values
here as there.

A road is one displacement ``q(t)`` [m]: it drives input column 0 of ``E``
and ``D`` (``road_input=0``, the others are zero), another column, or every
column (``road_input="all"``, e.g. several wheels on one profile without
wheelbase lag). With ``input_y``, the lateral position of each column's
contact, each column gets its own wheel path ``road.track(y)``: a two-track
ISO 8608 road or a bump under one side (:mod:`delaysusp.model.roads.tracks`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..model.dde import LinearDDE
from ..model.force_law import ForceLaw
from ..model.roads import Road
from ..signals.comfort import SeatComfort, seat_comfort
from .integrate import (
    DEFAULT_STATE_BOUND,
    MAX_RUN_BYTES,
    Delays,
    Method,
    Trajectory,
    check_step,
    default_step,
    integrate_dde,
    prepare_grid,
    resolve_law_delays,
)

__all__ = ["SystemResult", "simulate_system", "signal_names", "uniform_samples"]


def signal_names(names: Sequence[str], size: int, prefix: str) -> tuple[str, ...]:
    """``names``, or ``prefix0, prefix1, ...`` for a system that does not name them."""
    return tuple(names) if names else tuple(f"{prefix}{k}" for k in range(size))


def uniform_samples(traj: Trajectory, grid) -> tuple[np.ndarray, ...]:
    """``(t, x, y, w)`` at the uniform nodes ``k h`` of the valid solution.

    ``w`` holds the integrator's own input samples (right limits at jumps), so
    the road is not evaluated a second time; ``grid`` is the
    :func:`~delaysusp.simulation.integrate.prepare_grid` tuple of the run.
    """
    _, _, _, w_start, _, w_end = grid
    idx = traj.uniform[traj.uniform <= traj.steps]
    w_nodes = np.concatenate([w_start, w_end[-1:]])  # w_end[-1] is w(T)
    return traj.t[idx], traj.x[idx], traj.y[idx], w_nodes[idx]


@dataclass(frozen=True, eq=False)
class SystemResult:
    """One simulation of a :class:`~delaysusp.model.dde.LinearDDE`: indices, series, how it ended.

    Attributes
    ----------
    t : ndarray
        Uniform sample times ``k dt`` [s] up to the end of the valid solution
        (empty when series were not kept).
    signals : dict of str -> ndarray
        Each output at ``t``, by ``dde.output_names`` (``y0, y1, ...`` if unnamed).
    states : dict of str -> ndarray
        Each state at ``t``, by ``dde.state_names`` (``x0, ...`` if unnamed).
    road_displacement : ndarray
        The road input ``q`` [m] at ``t``.
    rms, peak : dict of str -> float
        RMS ``sqrt((1/T) int_0^T y^2 dt)`` and ``max |y|`` of each output over
        the simulated window (up to ``diverged_at`` if it diverged), in the
        output's own unit.
    diverged : bool
        A state became non-finite or exceeded ``state_bound``.
    diverged_at : float or None
        When [s].
    dt : float
        Uniform step used [s].
    delays : dict of str -> float
        The value of each named delay [s].
    duration : float
        Requested duration [s].
    steps : int
        RK4 steps taken.
    dde : LinearDDE
    road : Road
    comfort : SeatComfort or None
        ISO 2631-1 comfort of the acceleration outputs recognised by name
        (:func:`~delaysusp.signals.comfort.seat_comfort`): W_k on
        ``*_acceleration`` (vertical, k = 1), W_e on ``pitch_acceleration``
        (k = 0.40 m/rad) and ``roll_acceleration`` (k = 0.63 m/rad), and the
        point vibration total value. The body's pitch and roll at its centre
        of gravity stand in for the seat's rotation (no seat position is
        modelled) and the point value combines the body's (or seat's) vertical
        with pitch and roll at one point. None when the run diverged, the
        series were not kept, or it is too short (fewer than 2 samples).
    """

    t: np.ndarray
    signals: dict[str, np.ndarray]
    states: dict[str, np.ndarray]
    road_displacement: np.ndarray
    rms: dict[str, float]
    peak: dict[str, float]
    diverged: bool
    diverged_at: float | None
    dt: float
    delays: dict[str, float]
    duration: float
    steps: int
    dde: LinearDDE | None = None
    road: Road | None = None
    comfort: SeatComfort | None = None

    def __repr__(self) -> str:
        status = f"diverged at {self.diverged_at:.4g} s" if self.diverged else "ok"
        delays = ", ".join(f"{k}={v:g} s" for k, v in self.delays.items())
        return (
            f"SystemResult({delays}, {self.duration:g} s, dt={self.dt:.3g} s, "
            f"{len(self.rms)} outputs, {status})"
        )

    @property
    def output_names(self) -> tuple[str, ...]:
        """The outputs, in the order of ``dde.C``'s rows."""
        return tuple(self.rms)

    @property
    def index_columns(self) -> tuple[str, ...]:
        """Keys of :meth:`indices`: ``rms_<output>`` ..., ``diverged``, ``peak_<output>`` ..., ``diverged_at``, ``dt``."""
        names = self.output_names
        return (
            *(f"rms_{k}" for k in names),
            "diverged",
            *(f"peak_{k}" for k in names),
            "diverged_at",
            "dt",
        )

    def indices(self) -> dict[str, float | bool | None]:
        """RMS and peak per output, divergence and step, keyed by :attr:`index_columns`."""
        return {
            **{f"rms_{k}": v for k, v in self.rms.items()},
            "diverged": bool(self.diverged),
            **{f"peak_{k}": v for k, v in self.peak.items()},
            "diverged_at": self.diverged_at,
            "dt": self.dt,
        }

    @property
    def t_end(self) -> float:
        """End of the valid solution [s]."""
        return self.diverged_at if self.diverged_at is not None else self.duration

    def to_dict(self, series: bool = False) -> dict:
        """JSON-ready summary; ``series=True`` adds the sampled outputs, states and road."""
        out = {
            "delays_s": dict(self.delays),
            "duration_s": self.duration,
            "dt_s": self.dt,
            "steps": self.steps,
            "outputs": list(self.output_names),
            "rms": dict(self.rms),
            "peak": dict(self.peak),
            "diverged": self.diverged,
            "diverged_at": self.diverged_at,
        }
        if self.road is not None:
            out["road"] = self.road.to_dict()
        out["comfort"] = None if self.comfort is None else self.comfort.to_dict()
        if series:
            out["t"] = self.t.tolist()
            out["signals"] = {k: v.tolist() for k, v in self.signals.items()}
            out["states"] = {k: v.tolist() for k, v in self.states.items()}
            out["road_displacement"] = self.road_displacement.tolist()
        return out


def _road_forcing(road: Road, m: int, road_input: int | Literal["all"], lags=None, tracks=None):
    """``w(t)`` with the road in the chosen input columns, zeros elsewhere.

    ``lags`` [s], one per input column: column ``j`` sees ``q(t - lags[j])``
    (a rear wheel on the front wheel's road), exactly: a pure input delay
    needs no state, the road is known at every time. ``tracks``: the road
    of each column (a wheel path of a road that differs left and right,
    :meth:`~delaysusp.model.roads.Road.track`); ``None``: ``road`` everywhere.
    """
    if road_input == "all":
        columns = list(range(m))
    elif isinstance(road_input, (int, np.integer)) and not isinstance(road_input, bool):
        if not 0 <= road_input < m:
            raise ValueError(f"road_input must be in 0..{m - 1} (the system has {m} inputs)")
        columns = [int(road_input)]
    else:
        raise ValueError(f"road_input must be an input index or 'all', got {road_input!r}")
    if tracks is None and (lags is None or not np.any(lags)):
        if m == 1:
            return road.displacement, columns

        def forcing(t):
            q = np.asarray(road.displacement(t), dtype=float).reshape(-1)
            w = np.zeros((q.size, m))
            w[:, columns] = q[:, None]
            return w

        return forcing, columns
    tracks = [road] * m if tracks is None else tracks
    lags = np.zeros(m) if lags is None else lags

    def lagged(t):
        t = np.asarray(t, dtype=float).reshape(-1)
        w = np.zeros((t.size, m))
        for j in columns:
            w[:, j] = np.asarray(tracks[j].displacement(t - lags[j]), dtype=float).reshape(-1)
        return w

    return lagged, columns


def _input_tracks(road: Road, input_y, m: int) -> list[Road] | None:
    """The road under each input column's contact at ``input_y`` [m]; None: one track."""
    if input_y is None:
        if road.multi_track:
            raise ValueError(
                f"the road ({road.to_dict()['kind']}) differs between left and right: "
                "give input_y, the lateral position of each input's contact"
            )
        return None
    ys = np.asarray(input_y, dtype=float).reshape(-1)
    if ys.size != m or not np.all(np.isfinite(ys)):
        raise ValueError(f"input_y must be {m} finite numbers [m] (one per input), got {input_y!r}")
    return [road.track(float(y)) for y in ys]


def _input_lags(input_delays, m: int) -> np.ndarray | None:
    if input_delays is None:
        return None
    lags = np.asarray(input_delays, dtype=float).reshape(-1)
    if lags.size != m or not (np.all(np.isfinite(lags)) and np.all(lags >= 0)):
        raise ValueError(
            f"input_delays must be {m} finite numbers >= 0 [s] (one per input), got {input_delays!r}"
        )
    return lags


def _check_size(dde: LinearDDE, nodes: int, duration: float, output_series: bool) -> None:
    """Refuse a run whose integrator arrays and kept series exceed ``MAX_RUN_BYTES``.

    The integrator's own estimate (:func:`~delaysusp.simulation.integrate.integrate_dde`:
    states, derivatives, outputs, input samples) plus, with ``output_series``, the
    uniform samples and the per-signal copies kept in the result (states and outputs
    twice, the inputs, the time and the road once).
    """
    n, m, p = dde.order, dde.E.shape[1], dde.C.shape[0]
    per_node = 4 * n + p + 3 * m + 9 + ((2 * (n + p) + m + 2) if output_series else 0)
    need = 8 * nodes * per_node
    if need > MAX_RUN_BYTES:
        longest = duration * MAX_RUN_BYTES / need
        raise ValueError(
            f"this run needs about {need / 1e9:.2g} GB ({nodes - 1} steps of a {n}-state "
            f"system, with its series); at most {MAX_RUN_BYTES / 1e9:.2g} GB: pass a larger "
            f"dt or a shorter duration (at most {longest:.4g} s at this step)"
        )


def simulate_system(
    dde: LinearDDE,
    delays: Delays,
    road: Road,
    duration: float,
    dt: float | None = None,
    *,
    history: Sequence[float] | None = None,
    output_series: bool = True,
    state_bound: float = DEFAULT_STATE_BOUND,
    road_input: int | Literal["all"] = 0,
    input_delays: Sequence[float] | None = None,
    input_y: Sequence[float] | None = None,
    force_laws: Sequence[ForceLaw] = (),
    method: Method = "auto",
) -> SystemResult:
    """Simulate ``dde`` with the given delays over ``road`` for ``duration``.

    Parameters
    ----------
    dde : LinearDDE
        The system (any number of states, inputs, outputs and named delays).
    delays : float, sequence of float or mapping of str to float
        Delays [s], >= 0: one number for all, one per ``dde.delay_names`` in
        that order, or ``{name: value}``
        (:func:`~delaysusp.simulation.integrate.resolve_delays`).
    road : Road
        Road displacement ``q(t)`` [m] (e.g. :class:`~delaysusp.model.roads.SpeedBump`).
    duration : float
        Simulated time [s], > 0.
    dt : float, optional
        Step [s]; default from the fastest mode, the road's highest frequency,
        the duration and the smallest positive delay
        (:func:`~delaysusp.simulation.integrate.default_step`). A step beyond
        RK4's stability limit is refused (:func:`~delaysusp.simulation.integrate.check_step`).
    history : array_like of n floats, optional
        Constant past state for ``t <= 0`` [SI]; zero by default.
    output_series : bool
        Keep the sampled outputs, states and road (``False``: indices only).
    state_bound : float
        Divergence threshold on any state [SI].
    road_input : int or "all"
        Input column(s) the road drives (module docstring); 0 by default.
    input_delays : sequence of float, optional
        Lag [s] of the road at each input column, ``w_j(t) = q(t - lag_j)``:
        a rear wheel ``L`` behind the front one at speed ``v`` sees the front
        wheel's road ``L / v`` later. Exact (the road is a known function; no
        state is added); the road's breakpoints are shifted with it.
    input_y : sequence of float, optional
        Lateral position [m] (left positive) of each input column's contact:
        column ``j`` sees the wheel path ``road.track(input_y[j])`` (a
        two-track or one-sided road, :mod:`delaysusp.model.roads.tracks`),
        lagged by ``input_delays[j]``. Required for such a road; a one-track
        road is the same under every contact.
    force_laws : sequence of ForceLaw
        Nonlinear delayed forces (at most 8) added to the linear system,
        ``x' += sum_j b_force_j F_j``, ``y += sum_j d_force_j F_j``, each on the
        delay its ``ForceLaw.delay`` names: a delay of ``dde``, or one given
        only for the laws in ``delays`` as a mapping. The default step counts
        each law at its stiffest (:func:`~delaysusp.simulation.integrate.law_stiffness`).
    method : {"auto", "compiled", "python", "reference"}
        ``auto`` (default): the uncompiled path for short work and while numba's
        cache is cold, the compiled kernel otherwise
        (:func:`~delaysusp.simulation.integrate.integrate_dde`); or one path.

    Returns
    -------
    SystemResult
    """
    laws = tuple(force_laws)
    taus, law_delays = resolve_law_delays(dde, delays, laws)
    every = np.concatenate([taus, law_delays])  # the delays the grid and the step follow
    duration = float(duration)
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be finite and > 0 [s], got {duration!r}")
    if dt is None:
        dt = default_step(dde, every, road.max_frequency, duration, laws)
    elif not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be finite and > 0 [s], got {dt!r}")
    else:
        check_step(dde, dt, laws)
    m = dde.E.shape[1]
    lags = _input_lags(input_delays, m)
    tracks = _input_tracks(road, input_y, m)
    forcing, columns = _road_forcing(road, m, road_input, lags, tracks)
    if tracks is None:
        breakpoints = np.asarray(road.breakpoints(duration), dtype=float)
        own = [breakpoints] * m
    else:
        own = [np.asarray(tr.breakpoints(duration), dtype=float) for tr in tracks]
        breakpoints = np.concatenate([own[j] for j in columns])
    if lags is not None or tracks is not None:
        shift = np.zeros(m) if lags is None else lags
        shifted = [own[j] + shift[j] for j in columns]
        breakpoints = np.unique(np.concatenate([breakpoints, *shifted]))
        breakpoints = breakpoints[breakpoints < duration]
    grid = prepare_grid(forcing, m, duration, dt, every, breakpoints)
    _check_size(dde, grid[0].size, duration, output_series)
    named = dict(zip(dde.delay_names, taus.tolist(), strict=True))
    for law, value in zip(laws, law_delays.tolist(), strict=True):
        named.setdefault(law.delay, value)  # a delay only the laws read
    traj = integrate_dde(
        dde,
        named if laws else taus,
        forcing,
        duration,
        dt,
        history=history,
        state_bound=state_bound,
        store=output_series,
        force_laws=laws,
        method=method,
        grid=grid,
    )
    outputs = signal_names(dde.output_names, dde.C.shape[0], "y")
    if output_series:
        t, x, y, w = uniform_samples(traj, grid)
        signals = {name: y[:, k].copy() for k, name in enumerate(outputs)}
        states = {
            name: x[:, k].copy()
            for k, name in enumerate(signal_names(dde.state_names, dde.order, "x"))
        }
        q = w[:, columns[0]].copy()
    else:
        t, signals, states, q = np.zeros(0), {}, {}, np.zeros(0)
    rms = traj.rms
    comfort = None if traj.diverged or not signals else seat_comfort(signals, traj.h)
    return SystemResult(
        t=t,
        signals=signals,
        states=states,
        road_displacement=q,
        rms={name: float(rms[k]) for k, name in enumerate(outputs)},
        peak={name: float(traj.peak[k]) for k, name in enumerate(outputs)},
        diverged=traj.diverged,
        diverged_at=traj.diverged_at,
        dt=traj.h,
        delays=dict(zip(dde.delay_names, taus.tolist(), strict=True)),
        duration=duration,
        steps=traj.steps,
        dde=dde,
        road=road,
        comfort=comfort,
    )
