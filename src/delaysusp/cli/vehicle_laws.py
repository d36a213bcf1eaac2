"""The vehicle side of ``control``, ``sweep`` and ``design``: the plant, its laws, its rides.

With ``--model`` a preset (other than the quarter car of the flags) or a
vehicle file, every delayed damper gets the law of ``--law`` and the flags of
:func:`~delaysusp.cli.options.add_law_options` (:mod:`delaysusp.model.vehicle.control`).
``--law constant`` without ``--gain`` keeps each damper's own ``c_r`` (the
preset's ``front_adjustable_damping``, ...). A matrix model file has no
dampers' points, so no law can act on it: refused.
"""

from __future__ import annotations

import argparse

from ..model.control_laws import ConstantDamping, ControlLaw
from .common import CliError, with_flags
from .options import LAW_FLAGS, law_from_args

__all__ = [
    "plant_from_args",
    "vehicle_law_from_args",
    "sweep_law_from_args",
    "vehicle_axis",
    "without_cr",
    "law_dict",
    "VEHICLE_LAW_FIELDS",
    "ride_dict",
    "describe_ride",
    "describe_law",
]


def plant_from_args(args: argparse.Namespace, system, command: str):
    """The :class:`~delaysusp.studies.vehicle_control.VehiclePlant` of ``--model`` (one line if not)."""
    from ..studies.vehicle_control import VehiclePlant

    if system.vehicle is None:
        raise CliError(
            f"{command} --model {system.source}: a control law acts through a vehicle's delayed "
            "dampers and reads their points; a matrix model file has none (use a preset or a "
            "vehicle file of parts)"
        )
    return VehiclePlant(system.vehicle, getattr(args, "delays", "shared"))


def vehicle_law_from_args(args: argparse.Namespace, plant, name: str):
    """The law of every delayed damper: one law, or for ``constant`` without ``--gain`` each
    damper's own ``c_r``."""
    law = law_from_args(without_cr(args), name)
    if name == "constant" and args.gain is None:
        rows = plant.model.delayed_damper_rows
        try:
            return {r.name: ConstantDamping(cr=r.damping, **_band(law)) for r in rows}
        except ValueError as exc:
            raise with_flags(exc, LAW_FLAGS) from None
    return law


def _band(law: ControlLaw) -> dict:
    return {"c_min": law.c_min, "c_max": law.c_max, "semiactive": law.semiactive}


def without_cr(args: argparse.Namespace) -> argparse.Namespace:
    """``args`` with the quarter car's ``--cr`` out of the way (a vehicle's dampers have their own)."""
    copy = argparse.Namespace(**vars(args))
    if copy.gain is None:
        copy.adjustable_damping = 0.0
    return copy


#: Fields of a law that the flags set for the whole vehicle (``--law``, ``--c-min``,
#: ``--c-max``, ``--damper``): the top level of :func:`law_dict` for a law per damper.
VEHICLE_LAW_FIELDS = ("law", "c_min", "c_max", "semiactive")


def law_dict(law) -> dict:
    """JSON of one law, or of a law per damper.

    One law (every damper alike): its ``to_dict()``. A law per damper: each
    damper's ``to_dict()`` under ``per_damper`` (by damper name), and at the
    top level only the fields of :data:`VEHICLE_LAW_FIELDS` that every damper
    shares; a damper's own fields (``cr``, ``formula``, ...) are only its own.
    """
    if isinstance(law, ControlLaw):
        return law.to_dict()
    each = {name: lw.to_dict() for name, lw in law.items()}
    first, *rest = each.values()
    shared = {
        f: first[f]
        for f in VEHICLE_LAW_FIELDS
        if f in first and all(d.get(f) == first[f] for d in rest)
    }
    return {**shared, "per_damper": each}


def ride_dict(result) -> dict:
    """One ride's JSON: RMS, peak, ISO 2631-1 comfort and how it ended."""
    comfort = result.comfort
    return {
        "delays_s": dict(result.delays),
        "dt_s": result.dt,
        "rms": dict(result.rms),
        "peak": dict(result.peak),
        "weighted_rms": None if comfort is None else dict(comfort.weighted_rms),
        "point_vtv": None if comfort is None else comfort.point_vtv,
        "comfort": None if comfort is None else comfort.to_dict(),
        "diverged": result.diverged,
        "diverged_at": result.diverged_at,
    }


def describe_ride(ride: dict, indent: str = "      ") -> list[str]:
    """Text lines of one ride: RMS and peak per output, the weighted a_w where there is one."""
    aw = ride["weighted_rms"] or {}
    lines = [f"{indent}{'output':<28} {'RMS':>12} {'peak':>12} {'a_w (ISO 2631)':>15}"]
    for name, value in ride["rms"].items():
        w = f"{aw[name]:15.4g}" if name in aw else f"{'':15}"
        lines.append(f"{indent}{name:<28} {value:12.4g} {ride['peak'][name]:12.4g} {w}")
    return lines


def vehicle_axis(text: str, system):
    """An axis of a vehicle: ``tau``, one of its delays, a preset parameter or a law parameter.

    A law parameter (``gain``, ``csky``, ``alpha``, ...) is parsed as on the
    quarter car; anything else must be the model's (one line listing them).
    """
    from ..model.axes import parse_axis
    from ..model.parameters import CONTROL_PARAMETER_UNITS, canonical_parameter

    name = str(text).split(":")[0].strip()
    own = system.parameters
    delays = system.dde.delay_names
    try:
        if name not in own and name not in delays and name not in ("tau", "delay"):
            try:
                law_parameter = canonical_parameter(name, control=True)
            except ValueError:
                law_parameter = None
            if law_parameter in CONTROL_PARAMETER_UNITS or law_parameter == "adjustable_damping":
                return parse_axis(text, control=True)
        # "tau" is an axis of every model already: listed once in the message
        named = tuple(d for d in delays if d != "tau")
        return parse_axis(text, control=True, delays=named, parameters=own)
    except ValueError as exc:
        raise CliError(str(exc)) from None


def sweep_law_from_args(args: argparse.Namespace, plant):
    """The law of a vehicle sweep or design: ``None`` (the model's own delayed dampers) for the
    constant law without ``--gain`` on the ideal damper, else :func:`vehicle_law_from_args`."""
    damper = args.damper or ("ideal" if args.law == "constant" else "semiactive")
    if args.law == "constant" and args.gain is None and damper == "ideal":
        return None
    return vehicle_law_from_args(args, plant, args.law)


def describe_law(law) -> str:
    """One line: the law on every damper, each damper's, or the model's own dampers."""
    if law is None:
        return "the model's own delayed dampers"
    if isinstance(law, ControlLaw):
        return (
            law.describe()
            + " on every delayed damper (z2': the body point above it, z1': its wheel)"
        )
    return "; ".join(f"{name}: {lw.describe()}" for name, lw in law.items())
