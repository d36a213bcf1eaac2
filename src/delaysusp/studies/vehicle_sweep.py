"""The vehicle side of a sweep: a grid point of a vehicle model as a ride of its plant.

With a :class:`~delaysusp.studies.vehicle_control.VehiclePlant` in place of
the quarter car, a :class:`~delaysusp.studies.sweep.SweepSpec` point is
``(plant, law, delays)``: the law acts on every delayed damper
(:mod:`delaysusp.model.vehicle.control`; ``None``: the model's own dampers),
an axis may be one of the model's named delays (``tau_front``; ``tau`` sets
them all), a preset parameter (``front_distance``) or a law parameter, and
the point's values are :func:`~delaysusp.studies.vehicle_control.ride_indices`,
named by output. :func:`check_ride_sizes` sizes the rides at the grid's
corners before the sweep starts, so a sweep over the byte budget is refused
before its first simulation.
"""

from __future__ import annotations

from ..model.axes import CONTROL_PARAMETER_UNITS, Axis
from ..model.control_laws import ConstantDamping, ControlLaw
from ..model.roads import Road
from .vehicle_control import VehiclePlant, ride_index_columns, ride_index_units, ride_indices

__all__ = [
    "evaluate_vehicle_case",
    "apply_vehicle_axis",
    "law_with",
    "vehicle_law_dict",
    "vehicle_index_columns",
    "vehicle_index_units",
    "check_ride_sizes",
]

# One grid point of a vehicle: the plant, its law (one, one per damper, or None), its delays [s]
# (a type alias, not in __all__: autodoc cannot render a generic alias' signature).
VehicleCase = tuple[VehiclePlant, "ControlLaw | dict | None", dict]


def evaluate_vehicle_case(
    plant: VehiclePlant,
    law,
    delays: dict[str, float],
    road: Road,
    duration: float,
    dt: float | None,
    *,
    state_bound: float,
) -> dict:
    """The ride of one grid point, reduced to :func:`~delaysusp.studies.vehicle_control.ride_indices`."""
    return ride_indices(plant.ride(law, delays, road, duration, dt, state_bound=state_bound))


def _each(law) -> list:
    return [law] if isinstance(law, ControlLaw) else list(law.values())


def law_with(law, parameter: str, value: float):
    """``law`` (one, or one per damper) with a law parameter set on every damper."""
    if isinstance(law, ControlLaw):
        return law.with_parameter(parameter, value)
    if law is None and parameter == "gain":  # the model's own dampers: one c_r on every damper
        return ConstantDamping(cr=float(value))
    if law is None or not isinstance(law, dict):
        raise ValueError(f"axis {parameter} needs a control law (--law, --gain)")
    return {k: lw.with_parameter(parameter, value) for k, lw in law.items()}


def apply_vehicle_axis(
    axis: Axis, value: float, plant: VehiclePlant, law, delays: dict
) -> VehicleCase:
    """Put one axis value into ``(plant, law, delays)`` of a vehicle."""
    if axis.parameter == "tau":
        if axis.name in delays:
            return plant, law, {**delays, axis.name: float(value)}
        return plant, law, dict.fromkeys(delays, float(value))
    if axis.definition is not None or axis.parameter in plant.parameter_names:
        if axis.parameter.endswith("adjustable_damping") and law is not None:
            raise ValueError(
                f"axis {axis.name} sets the model's own delayed damping, which the control law "
                "replaces; sweep the law's gain instead"
            )
        return plant.with_parameter(axis.parameter, value), law, delays
    if axis.parameter == "adjustable_damping":
        law = ConstantDamping(cr=float(value)) if law is None else law
        if not all(isinstance(lw, ConstantDamping) for lw in _each(law)):
            raise ValueError("axis cr applies to the constant law only")
        return plant, law_with(law, "gain", value), delays
    if axis.parameter in CONTROL_PARAMETER_UNITS:
        return plant, law_with(law, axis.parameter, value), delays
    raise ValueError(
        f"axis {axis.name}: the model has no parameter {axis.parameter!r}; allowed: tau, "
        + ", ".join([*plant.delay_names, *plant.parameter_names])
    )


def vehicle_law_dict(law) -> dict | None:
    """JSON of the sweep's law: one law's, each damper's by name, or None (the model's own)."""
    if law is None:
        return None
    if isinstance(law, ControlLaw):
        return law.to_dict()
    return {name: lw.to_dict() for name, lw in law.items()}


def vehicle_index_columns(plant: VehiclePlant) -> tuple[str, ...]:
    """The values of each point, named by the model's outputs."""
    return ride_index_columns(plant.output_names)


def vehicle_index_units(plant: VehiclePlant) -> dict[str, str]:
    """Unit of each of :func:`vehicle_index_columns`."""
    return ride_index_units(plant.model.output_units)


def check_ride_sizes(
    cases: list[VehicleCase], road: Road, duration: float, dt: float | None
) -> None:
    """Refuse the sweep if a corner's ride exceeds the byte budget
    (:meth:`~delaysusp.studies.vehicle_control.VehiclePlant.ride_size`), before any ride runs.

    Each corner's ride at its own default step (the stiffest law of the corner
    sets it) or at ``dt``; points between corners are checked again as they run.
    """
    for plant, law, delays in cases:
        step = dt if dt is not None else plant.step(law, delays, road, duration)
        plant.ride_size(duration, step).check()
