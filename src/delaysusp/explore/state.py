"""The explorer's state: the case on the page and everything computed for it, without a page.

:class:`ExploreState` holds one case (a vehicle preset's parameters, the delay
``tau``, the road, the chart's axes) and computes, through the library only:

* the exact delay stability at the case (:func:`~delaysusp.analysis.stability.quarter_car_stability`
  for the paper's quarter car, :func:`~delaysusp.analysis.dde_stability.analyze_dde_stability`
  for the other presets, as ``delaysusp stability`` does), read at ``tau``;
* the rightmost characteristic roots (:func:`~delaysusp.analysis.roots.characteristic_roots`,
  continued from the previous point by :func:`~delaysusp.analysis.roots.continued_roots`);
* the time response over the road (:func:`~delaysusp.simulation.simulate.simulate`,
  :func:`~delaysusp.simulation.system.simulate_system`) and its ISO 2631-1 comfort;
* the exact frequency response (:func:`~delaysusp.analysis.response.frequency_response`);
* the stability chart over two chosen parameters (:mod:`delaysusp.explore.chart`: its axes, grid
  and the cache that keeps it while only the parameters on its axes change);
* the case as a ``--config`` TOML file (:mod:`delaysusp.cli.config`).

A move changes one number, and what does not depend on it is kept (one entry
each, :meth:`ExploreState._memo`): the assembled model and its exact analysis
up to ``tau_max`` while the delay moves (the analysis is read at ``tau``, and
the frequency response takes its verdict from it rather than analysing again),
the road under each contact, the roots while only the road or the duration
changes. The fields are :mod:`.fields`, the results :class:`~.point.PointResult`.

The page (:mod:`.app`) only shows these results; bad input raises
:class:`ExploreInputError` with one line for the page to show.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from types import SimpleNamespace
from typing import Any, TypeVar

import numpy as np

from ..analysis.batched import one_blas_thread
from ..analysis.dde_stability import analyze_dde_stability
from ..analysis.response import frequency_response
from ..analysis.roots import CharacteristicRoots, characteristic_roots, continued_roots
from ..analysis.stability import StabilityAnalysis, quarter_car_stability
from ..model.axes import Axis
from ..model.dde import LinearDDE
from ..model.parameters import DELAY
from ..model.quarter_car import QuarterCar, quarter_car_dde
from ..model.roads import KMH, ISO8608Road, Road, SineRoad, SpeedBump, StepRoad
from ..model.vehicle import PRESETS, get_preset, preset
from .cases import DEFAULT_SPEED_KMH, PAPER_CASES, PAPER_CR, ROADS
from .chart import (
    MODEL_CHART_BUDGET_S,
    MODEL_CHART_POINTS,
    QUARTER_CHART_POINTS,
    ChartCache,
    chart_axes,
)
from .fields import ExploreInputError, Field, field_for, format_value, nice_step
from .point import PointResult

__all__ = [
    "ExploreState",
    "ExploreInputError",
    "PointResult",
    "Field",
    "PAPER_CASES",
    "ROADS",
    "QUARTER_CAR",
    "format_value",
    "QUARTER_CHART_POINTS",
    "MODEL_CHART_BUDGET_S",
    "MODEL_CHART_POINTS",
]

_T = TypeVar("_T")

#: The paper's quarter car: its chart is the closed form of eq. (16)-(30) on the whole grid.
QUARTER_CAR = "quarter-car"
#: Rightmost roots shown (each conjugate pair once).
ROOT_COUNT = 4
#: Frequencies of the response [Hz]: 0.1 to 50 Hz, log spaced.
RESPONSE_HZ = np.logspace(-1, math.log10(50.0), 240)
#: Longest simulated time [s] and largest delay range [s] the page accepts (bounded work).
MAX_DURATION_S = 60.0
MAX_TAU_MAX_S = 2.0


class ExploreState:
    """The case on the page: a preset's parameters, the delay, the road and the chart's axes.

    Parameters
    ----------
    model : str
        A vehicle preset (:data:`delaysusp.model.vehicle.PRESETS`); ``quarter-car``
        (default) is the paper's car, which starts at the paper's case
        ``c_r = 1300`` N*s/m, ``tau = 0.024`` s.
    values : dict, optional
        Parameters changed from the preset's defaults [SI].
    tau : float, optional
        Delay [s].
    tau_max : float
        Largest delay analysed and charted [s].
    road : str
        One of :data:`ROADS`.
    speed_kmh : float, optional
        Vehicle speed [km/h] (bump and ISO 8608 roads).
    duration : float
        Simulated time [s].

    Raises
    ------
    ExploreInputError
        An unknown preset or a value out of range (one line).
    """

    def __init__(
        self,
        model: str = QUARTER_CAR,
        values: dict[str, float] | None = None,
        *,
        tau: float | None = None,
        tau_max: float = 0.3,
        road: str = "bump",
        speed_kmh: float | None = None,
        duration: float = 5.0,
        x: str | None = None,
        y: str = "tau",
    ) -> None:
        if model not in PRESETS:
            raise ExploreInputError(
                f"model {model!r} is not a preset; allowed: {', '.join(PRESETS)}"
            )
        self.model = model
        self.preset = get_preset(model)
        self.parameters = {p.name: p for p in self.preset.parameters}
        defaults = dict(self.preset.defaults)
        if "adjustable_damping" in defaults:  # the paper's case: c_r = 1300 N*s/m
            defaults["adjustable_damping"] = PAPER_CR
        self.fields: dict[str, Field] = {
            p.name: field_for(p, defaults[p.name]) for p in self.preset.parameters
        }
        self.values: dict[str, float] = defaults
        self.tau_max = self._checked_tau_max(tau_max)
        self.fields["tau"] = Field(DELAY, 0.0, self.tau_max, nice_step(self.tau_max))
        self.tau = 0.024
        self.road = "bump"
        self.speed_kmh = DEFAULT_SPEED_KMH["bump"]
        self.duration = 5.0
        damping = next((n for n in self.parameters if n.endswith("adjustable_damping")), None)
        self.x = damping or next(iter(self.parameters))
        self.y = "tau"
        self._previous_roots: np.ndarray | None = None
        self._charts = ChartCache()
        self._memos: dict[str, tuple[tuple, Any]] = {}
        for name, value in (values or {}).items():
            self.set_value(name, value)
        if tau is not None:
            self.set_value("tau", tau)
        self.set_road(road, speed_kmh)
        self.set_value("duration", duration)
        self.set_axes(x or self.x, y)

    # ------------------------------------------------------------------ input

    @property
    def axis_names(self) -> list[str]:
        """Names a chart axis may take: ``tau`` and every model parameter."""
        return ["tau", *self.parameters]

    def value(self, name: str) -> float:
        """The current value of a parameter, ``tau``, ``tau_max``, ``speed`` or ``duration``."""
        if name == "tau":
            return self.tau
        if name == "tau_max":
            return self.tau_max
        if name == "speed":
            return self.speed_kmh
        if name == "duration":
            return self.duration
        return self.values[name]

    @staticmethod
    def _number(name: str, value: Any) -> float:
        if isinstance(value, bool):
            raise ExploreInputError(f"{name}: {value!r} is not a number")
        try:
            out = float(str(value).strip()) if isinstance(value, str) else float(value)
        except (TypeError, ValueError):
            raise ExploreInputError(f"{name}: {value!r} is not a number") from None
        if not math.isfinite(out):
            raise ExploreInputError(f"{name}: {value!r} is not finite")
        return out

    def _checked_tau_max(self, value: Any) -> float:
        v = self._number("tau_max", value)
        if not 0 < v <= MAX_TAU_MAX_S:
            raise ExploreInputError(
                f"tau_max must be in (0, {MAX_TAU_MAX_S:g}] s, got {format_value(v)}"
            )
        return v

    def set_value(self, name: str, value: Any) -> float:
        """Set one number from the page (text or number); returns it as stored.

        Raises
        ------
        ExploreInputError
            Not a number, not finite, or outside the parameter's allowed range
            (the message states it with its unit); the state is unchanged.
        """
        v = self._number(name, value)
        if name == "tau":
            if not 0 <= v <= self.tau_max:
                raise ExploreInputError(
                    f"tau must be in [0, {format_value(self.tau_max)}] s (tau_max), "
                    f"got {format_value(v)}"
                )
            self.tau = v
        elif name == "tau_max":
            v = self._checked_tau_max(v)
            if v < self.tau:
                raise ExploreInputError(
                    f"tau_max must be >= tau = {format_value(self.tau)} s, got {format_value(v)}"
                )
            self.tau_max = v
            self.fields["tau"] = Field(DELAY, 0.0, v, nice_step(v))
        elif name == "speed":
            if not 0 < v <= 500:
                raise ExploreInputError(f"speed must be in (0, 500] km/h, got {format_value(v)}")
            self.speed_kmh = v
        elif name == "duration":
            if not 0 < v <= MAX_DURATION_S:
                raise ExploreInputError(
                    f"duration must be in (0, {MAX_DURATION_S:g}] s, got {format_value(v)}"
                )
            self.duration = v
        elif name in self.parameters:
            try:
                self.parameters[name].check(v)
                self.preset.values(**{**self.values, name: v})
            except ValueError as exc:
                raise ExploreInputError(str(exc)) from None
            self.values[name] = v
        else:
            raise ExploreInputError(
                f"unknown value {name!r}; allowed: tau, tau_max, speed, duration, "
                + ", ".join(self.parameters)
            )
        return v

    def set_road(self, road: str, speed_kmh: float | None = None) -> None:
        """Choose the road (:data:`ROADS`); ``speed_kmh`` None: that road's default speed."""
        if road not in ROADS:
            raise ExploreInputError(f"road {road!r} is not allowed; allowed: {', '.join(ROADS)}")
        self.road = road
        self.set_value("speed", DEFAULT_SPEED_KMH[road] if speed_kmh is None else speed_kmh)

    def set_axes(self, x: str, y: str) -> None:
        """The chart's two axes: ``tau`` or model parameters, two different ones."""
        for name in (x, y):
            if name not in self.axis_names:
                raise ExploreInputError(
                    f"axis {name!r} is not allowed; allowed: {', '.join(self.axis_names)}"
                )
        if x == y:
            raise ExploreInputError(f"both chart axes are {x}; choose two different ones")
        self.x, self.y = x, y

    def apply_case(self, label: str) -> None:
        """One of the paper's cases (:data:`PAPER_CASES`), for a model with ``adjustable_damping``."""
        if label not in PAPER_CASES:
            raise ExploreInputError(f"case {label!r} unknown; allowed: {', '.join(PAPER_CASES)}")
        if "adjustable_damping" not in self.parameters:
            raise ExploreInputError(f"the paper's cases are for the quarter car, not {self.model}")
        case = PAPER_CASES[label]
        if case["tau"] > self.tau_max:
            self.set_value("tau_max", case["tau"])
        self.set_value("adjustable_damping", case["adjustable_damping"])
        self.set_value("tau", case["tau"])

    def move_to(self, x: float, y: float) -> None:
        """Move the point to a place on the chart, rounded to each field's step, clipped to range."""
        for name, v in ((self.x, x), (self.y, y)):
            f = self.fields[name]
            lo = 0.0 if name == "tau" else f.parameter.minimum
            hi = self.tau_max if name == "tau" else f.parameter.maximum
            v = min(max(round(round(float(v) / f.step) * f.step, 12), lo), hi)
            if f.parameter.positive and v <= 0:
                v = f.step
            self.set_value(name, v)

    # ------------------------------------------------------------------ the model

    @property
    def is_quarter_car(self) -> bool:
        return self.model == QUARTER_CAR

    def _memo(self, what: str, key: tuple, compute: Callable[[], _T]) -> _T:
        """``compute()``, kept while ``key`` is unchanged: one entry per ``what``.

        A move changes one number; what does not depend on it is kept (the
        model and its exact analysis while the delay moves, the roots while the
        road changes). A failed ``compute`` keeps nothing.
        """
        entry = self._memos.get(what)
        if entry is not None and entry[0] == key:
            return entry[1]
        value = compute()
        self._memos[what] = (key, value)
        return value

    def _model_key(self) -> tuple:
        return (self.model, tuple(self.values.items()))

    def car(self) -> QuarterCar:
        """The quarter car of the current values (the paper's model)."""
        return QuarterCar(**self.values)

    def vehicle(self, **changed: float):
        """The preset's assembled :class:`~delaysusp.model.vehicle.VehicleModel`."""
        if changed:
            return preset(self.model, **{**self.values, **changed})
        return self._memo("vehicle", self._model_key(), lambda: preset(self.model, **self.values))

    def dde(self) -> LinearDDE:
        """The current model's delay equations (one shared delay)."""
        if self.is_quarter_car:
            return self._memo("dde", self._model_key(), lambda: quarter_car_dde(self.car()))
        return self._memo("dde", self._model_key(), lambda: self.vehicle().dde.with_shared_delay())

    def road_model(self) -> Road:
        """The road of the page with the CLI's defaults for the rest (``delaysusp simulate``)."""
        v = self.speed_kmh * KMH
        if self.road == "bump":
            return SpeedBump(speed_m_s=v)
        if self.road == "iso8608":
            return ISO8608Road("C", speed_m_s=v, seed=0)
        if self.road == "sine":
            return SineRoad(amplitude=0.01, frequency=1.0, start=0.25)
        return StepRoad(height=0.01, start=0.25)

    def _road_inputs(self):
        """The road under each contact of the vehicle, as ``delaysusp simulate --model`` drives it."""
        from ..cli.road_options import road_inputs
        from ..cli.system_options import SelectedSystem

        def compute():
            vehicle = self.vehicle()
            system = SelectedSystem(vehicle.dde, self.model, vehicle)
            args = SimpleNamespace(side="both", coherence=None)
            return road_inputs(args, self.road_model(), system)

        return self._memo("road", (*self._model_key(), self.road, self.speed_kmh), compute)

    # ------------------------------------------------------------------ computing

    def stability(self) -> StabilityAnalysis:
        """Exact delay stability up to ``tau_max``, as ``delaysusp stability`` computes it.

        Independent of ``tau`` (read at it by the caller): kept while the delay moves.
        """

        def compute():
            if self.is_quarter_car:
                return quarter_car_stability(self.car(), self.tau_max)
            return analyze_dde_stability(self.dde(), self.tau_max)

        return self._memo("stability", (*self._model_key(), self.tau_max), compute)

    def roots(self, dde: LinearDDE | None = None) -> CharacteristicRoots:
        """The :data:`ROOT_COUNT` rightmost roots at ``tau``, continued from the last point."""
        if dde is not None and dde is not self.dde():
            return self._roots(dde)
        return self._memo("roots", (*self._model_key(), self.tau), lambda: self._roots(self.dde()))

    def _roots(self, dde: LinearDDE) -> CharacteristicRoots:
        found = None
        if self._previous_roots is not None and self.tau > 0:
            found = continued_roots(dde, self.tau, self._previous_roots, ROOT_COUNT)
        if found is None:
            found = characteristic_roots(dde, self.tau, ROOT_COUNT)
        self._previous_roots = np.asarray(found.roots)
        return found

    #: The parts of :meth:`evaluate`; the page shows :data:`FIRST_PARTS` first, then the rest.
    PARTS = ("stability", "response", "simulation", "roots")
    FIRST_PARTS = ("stability", "response")

    def evaluate(self, parts: tuple[str, ...] | None = None) -> PointResult:
        """Everything at the current point; a part that fails leaves its message in ``errors``.

        ``parts``: only these of :data:`PARTS` (:meth:`complete` adds the rest
        later: the page shows the verdict before the simulation and the roots,
        the slow parts after a jump to a long delay or on a random road).
        """
        return self.complete(PointResult(), parts)

    def complete(self, out: PointResult, parts: tuple[str, ...] | None = None) -> PointResult:
        """Compute the ``parts`` (default: all) of ``out`` not computed yet, at the current point."""
        wanted = [p for p in (parts or self.PARTS) if p not in out.seconds]
        t0 = time.perf_counter()
        with one_blas_thread():  # small eigenproblems: extra BLAS threads only spin (batched.py)
            try:
                dde = self.dde()
            except ValueError as exc:
                out.errors["model"] = str(exc)
                return out
            compute = {
                "stability": self._eval_stability,
                "response": lambda o: self._eval_response(o, dde),
                "simulation": self._eval_simulation,
                "roots": lambda o: setattr(o, "roots", self.roots(dde)),
            }
            for name in wanted:
                start = time.perf_counter()
                try:
                    compute[name](out)
                except (ValueError, RuntimeError, ArithmeticError, np.linalg.LinAlgError) as exc:
                    out.errors[name] = str(exc) or type(exc).__name__
                out.seconds[name] = time.perf_counter() - start
        out.seconds["total"] = out.seconds.get("total", 0.0) + time.perf_counter() - t0
        return out

    def _eval_stability(self, out: PointResult) -> None:
        out.stability = self.stability()
        out.unstable_roots = int(out.stability.unstable_roots_at(self.tau))
        out.stable = out.unstable_roots == 0

    def _eval_response(self, out: PointResult, dde: LinearDDE) -> None:
        lags = None
        if not self.is_quarter_car:
            lags = self._road_inputs().lags or [0.0] * dde.E.shape[1]
        # the verdict of the exact analysis up to tau_max (kept, made by the stability part),
        # read at tau: the crossing analysis frequency_response would otherwise run again
        try:
            stable: bool | None = bool(self.stability().is_stable_at(self.tau))
        except (ValueError, RuntimeError, ArithmeticError, np.linalg.LinAlgError):
            stable = None  # frequency_response tries its own
        out.response = frequency_response(
            dde, self.tau, RESPONSE_HZ, input_delays=lags, stable=stable
        )

    def _eval_simulation(self, out: PointResult) -> None:
        from ..simulation.simulate import simulate
        from ..simulation.system import simulate_system

        if self.is_quarter_car:
            run = simulate(
                self.car(), self.tau, self.road_model(), self.duration, method="compiled"
            )
            out.simulation = run
            aw = None if run.diverged else run.weighted_rms
            if aw is not None:
                out.comfort = {"body_acceleration": aw}
                out.comfort_weighting = {"body_acceleration": "W_k"}
            return
        vehicle = self.vehicle()
        inputs = self._road_inputs()
        run = simulate_system(
            vehicle.dde,
            self.tau,
            inputs.road,
            self.duration,
            road_input="all",
            input_delays=inputs.lags,
            input_y=inputs.input_y,
            method="compiled",
        )
        out.simulation = run
        if run.comfort is not None:
            out.comfort = dict(run.comfort.weighted_rms)
            out.comfort_weighting = dict(run.comfort.weighting)
            out.point_vtv = run.comfort.point_vtv

    # ------------------------------------------------------------------ the chart

    def chart_axes(self, points: int | None = None) -> tuple[Axis, Axis]:
        """The chart's axes over the fields' ranges (``points`` per parameter axis)."""
        return chart_axes(self, points)

    def chart(self):
        """The stability chart over the two axes (cached while only the axis values change).

        Returns a :class:`~delaysusp.analysis.chart.StabilityChart` (quarter car) or
        :class:`~delaysusp.analysis.model_chart.ModelChart` (a preset's exact analyses,
        on a grid sized to about :data:`~.chart.MODEL_CHART_BUDGET_S`); no spectral spot
        checks (``delaysusp chart`` makes them). See :class:`~.chart.ChartCache`.
        """
        return self._charts.chart(self)

    # ------------------------------------------------------------------ the case as a file

    def to_toml(self) -> str:
        """The case as a ``--config`` file: ``delaysusp <command> --config case.toml`` reproduces it.

        The quarter car's parameters go in ``[model]`` (:mod:`delaysusp.cli.config`);
        a preset's in each command's table as ``model`` and ``param``. The
        ``[explore]`` table reopens the case in the explorer.
        """
        lines = [
            "# delaysusp explore: one case. Reproduce it with",
            "#   delaysusp stability --config case.toml   (also: roots, simulate, response, chart,",
            "#   explore)",
            "",
        ]
        if self.is_quarter_car:
            lines.append("[model]")
            lines += [f"{k} = {v!r}" for k, v in self.values.items()]
            lines.append("")
            model: list[str] = []
        else:
            params = ", ".join(f'"{k}={v!r}"' for k, v in self.values.items())
            model = [f'model = "{self.model}"', f"param = [{params}]"]
        tau = repr(self.tau)
        road = [f'road = "{self.road}"', f"duration = {self.duration!r}"]
        if self.road in ("bump", "iso8608"):
            road.append(f"speed = {self.speed_kmh!r}")
        x, y = self._charts.written_axes(self)
        chart = [f'x = "{x.name}:{x.start!r}:{x.stop!r}:{x.count}"']
        chart.append(f'y = "{y.name}:{y.start!r}:{y.stop!r}:{y.count}"')
        if "tau" not in (self.x, self.y):
            chart.append(f"tau = {tau}")
        tables = {
            "stability": [f"tau_max = {self.tau_max!r}"],
            "roots": [f"tau = {tau}"],
            "simulate": [f"tau = {tau}", *road],
            "response": [f"tau = {tau}"],
            "chart": chart,
            "explore": [
                f"tau = {tau}",
                f"tau_max = {self.tau_max!r}",
                *road,
                f'x_axis = "{self.x}"',
                f'y_axis = "{self.y}"',
            ],
        }
        for table, body in tables.items():
            lines.append(f"[{table}]")
            lines += model + body
            lines.append("")
        return "\n".join(lines)
