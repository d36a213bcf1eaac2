"""Parameter axes for grid commands: ``NAME:START:STOP:COUNT``.

``START`` and ``STOP`` are both included, ``COUNT`` points evenly spaced
(``numpy.linspace``). ``NAME`` is ``tau`` (the delay [s]) or a
:class:`~delaysusp.model.quarter_car.QuarterCar` field, by its full name (``-`` or ``_``)
or by the paper's symbol::

    cr:500:3000:251        adjustable damping c_r from 500 to 3000 N*s/m
    tau:0:0.3:301          delay from 0 to 0.3 s in 1 ms steps
    k2:15000:40000:101     suspension stiffness [N/m]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from .quarter_car import QuarterCar

__all__ = [
    "Axis",
    "parse_axis",
    "canonical_parameter",
    "PARAMETER_UNITS",
    "PARAMETER_ALIASES",
    "CONTROL_PARAMETER_UNITS",
]

#: Canonical parameter -> unit.
PARAMETER_UNITS = {
    "tau": "s",
    "sprung_mass": "kg",
    "unsprung_mass": "kg",
    "suspension_stiffness": "N/m",
    "tire_stiffness": "N/m",
    "base_damping": "N*s/m",
    "adjustable_damping": "N*s/m",
}
#: Accepted short names (paper symbols) -> canonical parameter.
PARAMETER_ALIASES = {
    "cr": "adjustable_damping",
    "c_r": "adjustable_damping",
    "m2": "sprung_mass",
    "m1": "unsprung_mass",
    "k2": "suspension_stiffness",
    "k1": "tire_stiffness",
    "c2": "base_damping",
    "delay": "tau",
}
#: Control-law parameters (:mod:`delaysusp.model.control_laws`), accepted with ``control=True``.
CONTROL_PARAMETER_UNITS = {
    "gain": "N*s/m",
    "sky_gain": "N*s/m",
    "ground_gain": "N*s/m",
    "alpha": "1",
    "c_min": "N*s/m",
    "c_max": "N*s/m",
}
_CONTROL_ALIASES = {"csky": "sky_gain", "cgnd": "ground_gain", "cmin": "c_min", "cmax": "c_max"}
_POSITIVE = {"sprung_mass", "unsprung_mass", "suspension_stiffness", "tire_stiffness"}
_MAX_COUNT = 100_000
assert set(PARAMETER_UNITS) == {"tau"} | {f.name for f in fields(QuarterCar)}


def canonical_parameter(name: str, *, control: bool = False) -> str:
    """Canonical parameter for a name or alias (``cr`` -> ``adjustable_damping``).

    With ``control=True`` the control-law parameters of
    :data:`CONTROL_PARAMETER_UNITS` (aliases ``csky``, ``cgnd``, ``cmin``, ``cmax``) are known too.

    Raises
    ------
    ValueError
        Unknown name; the message lists the accepted ones.
    """
    key = name.strip().lower().replace("-", "_")
    if key in PARAMETER_UNITS:
        return key
    if key in PARAMETER_ALIASES:
        return PARAMETER_ALIASES[key]
    extra: list[str] = []
    if control:
        if key in CONTROL_PARAMETER_UNITS:
            return key
        if key in _CONTROL_ALIASES:
            return _CONTROL_ALIASES[key]
        extra = sorted(CONTROL_PARAMETER_UNITS) + sorted(_CONTROL_ALIASES)
    known = ", ".join(sorted(PARAMETER_UNITS) + sorted(PARAMETER_ALIASES) + extra)
    raise ValueError(f"unknown parameter {name!r}; known: {known}")


@dataclass(frozen=True)
class Axis:
    """One grid axis.

    Attributes
    ----------
    name : str
        The name as written (CSV column header), e.g. ``cr``.
    parameter : str
        Canonical parameter: ``tau`` or a QuarterCar field.
    start, stop : float
        First and last value (both included), in the parameter's SI unit.
    count : int
        Number of points, >= 1.
    """

    name: str
    parameter: str
    start: float
    stop: float
    count: int

    @property
    def values(self) -> np.ndarray:
        """The ``count`` values from ``start`` to ``stop`` inclusive."""
        return np.linspace(self.start, self.stop, self.count)

    @property
    def unit(self) -> str:
        """SI unit of the parameter."""
        return PARAMETER_UNITS.get(self.parameter) or CONTROL_PARAMETER_UNITS[self.parameter]

    @property
    def label(self) -> str:
        """Axis label with unit, e.g. ``cr [N*s/m]``."""
        return f"{self.name} [{self.unit}]"

    @property
    def is_delay(self) -> bool:
        return self.parameter == "tau"

    def __str__(self) -> str:
        return f"{self.name}:{self.start:g}:{self.stop:g}:{self.count}"

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "parameter": self.parameter,
            "start": self.start,
            "stop": self.stop,
            "count": self.count,
            "unit": self.unit,
        }


def _number(text: str, what: str, spec: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"axis {spec!r}: {what} {text!r} is not a number") from None
    if not math.isfinite(value):
        raise ValueError(f"axis {spec!r}: {what} {text!r} is not finite")
    return value


def parse_axis(spec: str, *, control: bool = False) -> Axis:
    """Parse ``NAME:START:STOP:COUNT`` into an :class:`Axis`.

    ``control=True`` also accepts the control-law parameters (``gain``,
    ``csky``, ``cgnd``, ``alpha``, ``cmin``, ``cmax``); their ranges are
    checked by the law itself.

    Raises
    ------
    ValueError
        Wrong number of fields, unknown parameter, non-numeric or non-finite
        bounds, COUNT not an integer >= 1 (or > 100000), START == STOP with
        COUNT > 1, or values outside the parameter's physical range
        (masses and stiffnesses > 0, dampings and tau >= 0).
    """
    if not isinstance(spec, str):
        raise ValueError(f"axis must be a string NAME:START:STOP:COUNT, got {spec!r}")
    parts = spec.split(":")
    if len(parts) != 4:
        raise ValueError(
            f"axis {spec!r} must be NAME:START:STOP:COUNT (e.g. cr:500:3000:251), "
            f"got {len(parts)} field(s)"
        )
    name, start_t, stop_t, count_t = (p.strip() for p in parts)
    if not name:
        raise ValueError(f"axis {spec!r}: empty parameter name")
    parameter = canonical_parameter(name, control=control)
    start = _number(start_t, "START", spec)
    stop = _number(stop_t, "STOP", spec)
    try:
        count = int(count_t)
    except ValueError:
        raise ValueError(f"axis {spec!r}: COUNT {count_t!r} is not an integer") from None
    if count < 1:
        raise ValueError(f"axis {spec!r}: COUNT must be >= 1, got {count}")
    if count > _MAX_COUNT:
        raise ValueError(f"axis {spec!r}: COUNT must be <= {_MAX_COUNT}, got {count}")
    if count > 1 and start == stop:
        raise ValueError(f"axis {spec!r}: START == STOP needs COUNT = 1")
    if count == 1 and start != stop:
        raise ValueError(f"axis {spec!r}: COUNT = 1 needs START == STOP")
    low = min(start, stop)
    if parameter in _POSITIVE and low <= 0:
        raise ValueError(f"axis {spec!r}: {parameter} must be > 0 [{PARAMETER_UNITS[parameter]}]")
    if parameter not in _POSITIVE and low < 0:
        unit = PARAMETER_UNITS.get(parameter) or CONTROL_PARAMETER_UNITS[parameter]
        raise ValueError(f"axis {spec!r}: {parameter} must be >= 0 [{unit}]")
    return Axis(name=name, parameter=parameter, start=start, stop=stop, count=count)
