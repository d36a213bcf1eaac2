"""Control laws on every corner of a vehicle: exact stability and the ride, one case at a time.

:class:`VehiclePlant` is a vehicle model (:mod:`delaysusp.model.vehicle`) as
``control``, ``sweep`` and ``design`` use it: each delayed damper gets the law
(:mod:`delaysusp.model.vehicle.control`), the rear contacts see the front
road ``(x_front - x) / v`` later, and a road that differs left and right
(two-track ISO 8608, a one-sided bump) drives each contact with its own wheel
path. :meth:`VehiclePlant.ride` simulates one law at given delays
(:func:`~delaysusp.simulation.system.simulate_system`; semi-active laws as
one force law per damper on its delay), :meth:`VehiclePlant.stability` is the
exact analysis of the ideal law (:func:`~delaysusp.analysis.law_stability.vehicle_law_stability`).

Indices of a ride (:func:`ride_indices`): the RMS and peak of every output by
name (``rms_front_suspension_travel``, ``peak_rear_tire_load``, ...), the ISO
2631-1 weighted RMS of each acceleration output (``aw_body_acceleration``,
``aw_pitch_acceleration``, ``aw_seat_acceleration``; W_k vertical, W_e for
pitch and roll, :func:`~delaysusp.signals.comfort.seat_comfort`), the point
vibration total value ``point_vtv``, divergence and step.

Every ride is sized before anything is allocated (:meth:`VehiclePlant.ride_size`):
its nodes times the bytes each node holds, the integrator's arrays and the
series the ride keeps, refused above the byte budget of every other run
(:data:`~delaysusp.simulation.integrate.MAX_RUN_BYTES`), the limit stated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..analysis.law_stability import VehicleLawStability, vehicle_law_stability
from ..model.roads import Road
from ..model.vehicle import VehicleModel, preset
from ..model.vehicle.control import LawAssignment, stiffest_closed_loop, vehicle_closed_loop
from ..simulation.integrate import DEFAULT_STATE_BOUND, MAX_RUN_BYTES, default_step
from ..simulation.system import SystemResult, simulate_system

__all__ = [
    "VehiclePlant",
    "RideSize",
    "ride_indices",
    "ride_index_columns",
    "ride_index_units",
    "GRAVITY",
]

#: Standard gravity [m/s^2] (as ``QuarterCar.static_tire_load``).
GRAVITY = 9.80665


@dataclass(frozen=True)
class RideSize:
    """The size of one ride, estimated before it allocates anything.

    Attributes
    ----------
    steps : int
        Uniform RK4 steps ``ceil(duration / dt)`` (the few breakpoint nodes aside).
    dt : float
        The step [s].
    bytes_per_node : int
        Memory each node holds [bytes] (:meth:`VehiclePlant.ride_size`).
    bytes : int
        ``(steps + 1) * bytes_per_node`` [bytes].
    limit : int
        The budget [bytes], :data:`~delaysusp.simulation.integrate.MAX_RUN_BYTES`.
    """

    steps: int
    dt: float
    bytes_per_node: int
    bytes: int
    limit: int

    @property
    def max_duration(self) -> float:
        """The longest ride [s] within :attr:`limit` at this step."""
        return (self.limit // self.bytes_per_node - 1) * self.dt

    def check(self) -> None:
        """Refuse a ride above :attr:`limit`: one line with the need, the limit and the way out."""
        if self.bytes > self.limit:
            raise ValueError(
                f"this ride needs about {self.bytes / 1e9:.2g} GB ({self.steps:.3g} steps of "
                f"{self.dt:.3g} s); at most {self.limit / 1e9:.2g} GB: pass a shorter duration "
                f"(at most {self.max_duration:.4g} s at this step)"
            )

    def to_dict(self) -> dict:
        return {
            "steps": self.steps,
            "dt_s": self.dt,
            "bytes_per_node": self.bytes_per_node,
            "bytes": self.bytes,
            "limit_bytes": self.limit,
        }


@dataclass(frozen=True, eq=False)
class VehiclePlant:
    """A vehicle model whose delayed dampers take a control law.

    Parameters
    ----------
    model : VehicleModel
        The assembled model (a preset or a vehicle file).
    delays_layout : str
        The preset's delay layout (``shared``, ``per-axle``, ``per-corner``),
        to rebuild it with a parameter changed.
    """

    model: VehicleModel
    delays_layout: str = "shared"

    @classmethod
    def from_preset(cls, name: str, *, delays: str = "shared", **params) -> VehiclePlant:
        """The preset ``name`` with ``params`` [SI] and delay layout ``delays``."""
        return cls(preset(name, delays=delays, **params), delays)

    @property
    def delay_names(self) -> tuple[str, ...]:
        return self.model.delay_names

    @property
    def output_names(self) -> tuple[str, ...]:
        return self.model.dde.output_names

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """The preset's parameters (empty for a model not built from a preset)."""
        return tuple(self.model.parameters) if self.model.preset else ()

    def with_parameter(self, name: str, value: float) -> VehiclePlant:
        """The same preset with one parameter changed (its range checked)."""
        if not self.model.preset:
            raise ValueError(f"{name}: only a preset's parameters can be varied")
        if name not in self.model.parameters:
            raise ValueError(
                f"{self.model.preset} has no parameter {name!r}; allowed: "
                + ", ".join(self.model.parameters)
            )
        params = {**self.model.parameters, name: float(value)}
        return VehiclePlant.from_preset(self.model.preset, delays=self.delays_layout, **params)

    def delays(self, tau: float, overrides: dict[str, float] | None = None) -> dict[str, float]:
        """Every delay [s]: ``tau``, with ``overrides`` by name (unknown names refused)."""
        out = dict.fromkeys(self.delay_names, float(tau))
        for name, value in (overrides or {}).items():
            if name not in out:
                raise ValueError(
                    f"the model has no delay {name!r}; allowed: {', '.join(self.delay_names)}"
                )
            out[name] = float(value)
        return out

    def static_tire_loads(self) -> dict[str, float]:
        """Each tire's static load [N] under gravity, by its ``*_tire_load`` output.

        The static deflection solves ``K q_s = f_g`` with ``f_g = -g m_b`` on
        each body's bounce coordinate (about the CG, so no moment); a tire's
        load is ``-k_t z_wheel(q_s)``, its output row with the sign turned
        (loads pushing up positive). The loads add up to the weight ``g sum m``.
        """
        model = self.model
        coords = model.coordinates
        f = np.zeros(len(coords))
        for body in model.vehicle.bodies:
            f[coords.index(body.states[body.dofs.index("bounce")])] = -GRAVITY * body.mass
        q = np.linalg.solve(model.stiffness_matrix, f)
        n = len(coords)
        out = {}
        for o, row in zip(model.vehicle.outputs, model.dde.C, strict=True):
            if o.kind == "tire_load":
                out[o.name] = float(-row[:n] @ q)
        return out

    def road_lags(self, road: Road) -> list[float] | None:
        """Each contact's lag [s] behind the front-most one at the road's speed (None: no speed)."""
        speed = getattr(road, "speed_m_s", None)
        if speed is None:
            return None
        x = [float(v) for v in self.model.contact_x]
        return [(max(x) - xi) / speed for xi in x]

    def step(self, law: LawAssignment | None, delays, road: Road, duration: float) -> float:
        """Default step [s]: from the ideal law that bounds the law's modes (as the quarter car)."""
        dde = self.model.dde if law is None else stiffest_closed_loop(self.model, law)
        return default_step(dde, list(delays.values()), road.max_frequency, duration)

    def ride(
        self,
        law: LawAssignment | None,
        delays: dict[str, float],
        road: Road,
        duration: float,
        dt: float | None = None,
        *,
        state_bound: float = DEFAULT_STATE_BOUND,
        output_series: bool = True,
    ) -> SystemResult:
        """Simulate ``law`` on every delayed damper at ``delays`` [s] over ``road``.

        Ideal linear laws are their :class:`~delaysusp.model.dde.LinearDDE`;
        semi-active and switching laws one force law per damper on its own
        delay. ``output_series`` (default) keeps the series for the ISO 2631-1
        comfort. ``None``: the model's own delayed dampers. A ride above the
        byte budget is refused before it allocates (:meth:`ride_size`).
        """
        dde, force_laws = vehicle_closed_loop(self.model, law)
        if dt is None:
            dt = self.step(law, delays, road, duration)
        self.ride_size(duration, dt, output_series=output_series).check()
        kwargs = {"force_laws": force_laws} if force_laws else {}
        return simulate_system(
            dde,
            delays,
            road,
            duration,
            dt,
            state_bound=state_bound,
            road_input="all",
            input_delays=self.road_lags(road),
            input_y=[float(v) for v in self.model.contact_y] if road.multi_track else None,
            output_series=output_series,
            **kwargs,
        )

    def ride_size(self, duration: float, dt: float, *, output_series: bool = True) -> RideSize:
        """The memory of a ride of ``duration`` [s] at step ``dt`` [s], before allocating it.

        Per node [8-byte floats], with ``n`` states, ``p`` outputs and ``m``
        road inputs of the model:

        * the integrator's arrays, as :func:`~delaysusp.simulation.integrate.integrate_dde`
          counts them: ``X``, ``Fs``, ``Fe`` (``3 n``), ``Y`` (``p``, when the series are
          kept), the input samples (``3 m``) and the grid (4);
        * the series a ride keeps (:func:`~delaysusp.simulation.system.simulate_system`):
          the uniform samples of ``t, x, y, w`` (``1 + n + p + m``), their copies by name
          (``n + p + 1``) and the comfort filter's output and its square (2).

        Semi-active laws add no state (a force law reads the delayed state), so
        the same count holds for every law. Checked against the measured peak
        (``tracemalloc``) of the compiled path in ``tests/test_vehicle_control_cli.py``;
        the uncompiled path (lists of floats, up to about twice this) runs only
        work of a few seconds (:data:`~delaysusp.simulation.integrate.COMPILE_BUDGET`),
        tens of MB at most, far below the budget.
        """
        if not (math.isfinite(duration) and duration > 0):
            raise ValueError(f"duration must be finite and > 0 [s], got {duration!r}")
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be finite and > 0 [s], got {dt!r}")
        dde = self.model.dde
        n, p, m = dde.order, dde.C.shape[0], dde.E.shape[1]
        floats = 3 * n + 3 * m + 4
        if output_series:
            floats += p + (1 + n + p + m) + (n + p + 1) + 2
        ratio = min(float(duration) / float(dt), 1e30)  # far past any budget; inf if dt underflows
        steps = max(1, math.ceil(ratio - 1e-9))
        return RideSize(
            steps=steps,
            dt=float(dt),
            bytes_per_node=8 * floats,
            bytes=(steps + 1) * 8 * floats,
            limit=MAX_RUN_BYTES,
        )

    def stability(
        self,
        law: LawAssignment,
        tau_max: float,
        delays: dict[str, float] | None = None,
        *,
        delay_independent: bool = False,
        ray: bool = False,
    ) -> VehicleLawStability:
        """Exact stability of the ideal ``law`` (shared delay on ``[0, tau_max]``, and at ``delays``;
        options of :func:`~delaysusp.analysis.law_stability.vehicle_law_stability`)."""
        return vehicle_law_stability(
            self.model, law, tau_max, delays, delay_independent=delay_independent, ray=ray
        )

    def to_dict(self) -> dict:
        return {
            "model": self.model.preset or "file",
            "description": self.model.dde.description,
            "parameters": dict(self.model.parameters),
            "delays": self.delays_layout,
            "delay_names": list(self.delay_names),
            "dampers": [r.name for r in self.model.delayed_damper_rows],
            "outputs": list(self.output_names),
        }


def _accelerations(outputs) -> list[str]:
    from ..signals.comfort import seat_axis

    return [n for n in outputs if seat_axis(n) is not None]


def ride_index_columns(outputs) -> tuple[str, ...]:
    """The keys of :func:`ride_indices` for a model with these outputs, in order."""
    outputs = tuple(outputs)
    return (
        *(f"rms_{k}" for k in outputs),
        *(f"aw_{k}" for k in _accelerations(outputs)),
        "point_vtv",
        "diverged",
        *(f"peak_{k}" for k in outputs),
        "diverged_at",
        "dt",
    )


def ride_index_units(units: dict[str, str]) -> dict[str, str]:
    """Unit of each :func:`ride_indices` key, from the outputs' units."""
    out = {}
    for name, unit in units.items():
        out[f"rms_{name}"] = out[f"peak_{name}"] = unit
    for name in _accelerations(units):
        out[f"aw_{name}"] = units[name]
    return {**out, "point_vtv": "m/s^2", "diverged": "-", "diverged_at": "s", "dt": "s"}


def ride_indices(result: SystemResult) -> dict[str, float | bool | None]:
    """RMS, comfort, peak and divergence of one ride, keyed by :func:`ride_index_columns`.

    A diverged run has no comfort (NaN ``aw_*`` and ``point_vtv``).
    """
    c = result.comfort
    aw = {
        f"aw_{k}": (c.weighted_rms.get(k, math.nan) if c is not None else math.nan)
        for k in _accelerations(result.output_names)
    }
    vtv = c.point_vtv if c is not None and c.point_vtv is not None else math.nan
    base = result.indices()
    keys = ride_index_columns(result.output_names)
    values = {**base, **aw, "point_vtv": vtv}
    return {k: (float(values[k]) if isinstance(values[k], (float, np.floating)) else values[k])
            for k in keys}  # fmt: skip
