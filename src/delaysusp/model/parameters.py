"""The quarter car's parameters in one table: name, paper symbol, unit, range, aliases.

Every place that names a parameter takes it from here: the CLI's model flags
(``--sprung-mass``, ``--cr``), the ``[model]`` table of a config file
(``m2 = 350``), grid axes (``k2:15000:40000:101``) and their units. Symbols
are those of eq. (1) and Table 2 of Wang, Luo & Zhang (2023).

:class:`~delaysusp.model.quarter_car.QuarterCar` has one field per entry of
:data:`CAR_PARAMETERS`, in the same order (a test checks it). The delay
``tau`` is not a field of the car but an axis of every study, so it has an
entry of its own, :data:`DELAY`. The control laws' parameters
(:mod:`delaysusp.model.control_laws`) are known to :func:`canonical_parameter`
with ``control=True``.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "Parameter",
    "CAR_PARAMETERS",
    "CAR_PARAMETER_NAMES",
    "DELAY",
    "LAW_PARAMETERS",
    "PARAMETER_UNITS",
    "PARAMETER_ALIASES",
    "CONTROL_PARAMETER_UNITS",
    "canonical_parameter",
    "parameter",
]


@dataclass(frozen=True)
class Parameter:
    """One parameter.

    Attributes
    ----------
    name : str
        Canonical name: the :class:`~delaysusp.model.quarter_car.QuarterCar`
        field (``sprung_mass``), ``tau``, or the control law's field.
    symbol : str
        The paper's symbol (``m2``).
    unit : str
        SI unit, ASCII (``kg``, ``N*s/m``; ``1`` for a ratio).
    description : str
        Words for help texts (``body mass``).
    positive : bool
        ``True``: must be > 0; ``False``: must be >= 0.
    aliases : tuple of str
        Other accepted names, lower case (``m2``; ``cr`` and ``c_r``).
    """

    name: str
    symbol: str
    unit: str
    description: str
    positive: bool
    aliases: tuple[str, ...] = ()

    @property
    def bound(self) -> str:
        """The allowed range as text: ``> 0`` or ``>= 0``."""
        return "> 0" if self.positive else ">= 0"

    def admits(self, value: float) -> bool:
        """``value`` is in the allowed range (finiteness is the caller's check)."""
        return value > 0 if self.positive else value >= 0


#: The quarter car of eq. (1), in the order of QuarterCar's fields.
CAR_PARAMETERS: tuple[Parameter, ...] = (
    Parameter("sprung_mass", "m2", "kg", "body mass", True, ("m2",)),
    Parameter("unsprung_mass", "m1", "kg", "wheel mass", True, ("m1",)),
    Parameter("suspension_stiffness", "k2", "N/m", "suspension spring rate", True, ("k2",)),
    Parameter("tire_stiffness", "k1", "N/m", "tire stiffness", True, ("k1",)),
    Parameter("base_damping", "c2", "N*s/m", "instantaneous base damping", False, ("c2",)),
    Parameter(
        "adjustable_damping", "c_r", "N*s/m", "adjustable (delayed) damping", False, ("cr", "c_r")
    ),
)
CAR_PARAMETER_NAMES: tuple[str, ...] = tuple(p.name for p in CAR_PARAMETERS)

#: The damper's delay, eq. (1): ``F(t - tau)``.
DELAY = Parameter("tau", "tau", "s", "damper delay", False, ("delay",))

#: Parameters of the control laws (:mod:`delaysusp.model.control_laws`); each law checks its own.
LAW_PARAMETERS: tuple[Parameter, ...] = (
    Parameter("gain", "G", "N*s/m", "the law's gain", False),
    Parameter("sky_gain", "c_sky", "N*s/m", "skyhook gain", False, ("csky",)),
    Parameter("ground_gain", "c_gnd", "N*s/m", "groundhook gain", False, ("cgnd",)),
    Parameter("alpha", "alpha", "1", "hybrid skyhook share", False),
    Parameter("c_min", "c_min", "N*s/m", "damper minimum damping", False, ("cmin",)),
    Parameter("c_max", "c_max", "N*s/m", "damper maximum damping", False, ("cmax",)),
)

_MODEL = (DELAY, *CAR_PARAMETERS)
#: ``tau`` and every car parameter -> unit.
PARAMETER_UNITS: dict[str, str] = {p.name: p.unit for p in _MODEL}
#: Accepted short names (paper symbols, ``delay``) -> canonical parameter.
PARAMETER_ALIASES: dict[str, str] = {a: p.name for p in _MODEL for a in p.aliases}
#: Control-law parameter -> unit.
CONTROL_PARAMETER_UNITS: dict[str, str] = {p.name: p.unit for p in LAW_PARAMETERS}
_CONTROL_ALIASES = {a: p.name for p in LAW_PARAMETERS for a in p.aliases}
_BY_NAME = {p.name: p for p in (*_MODEL, *LAW_PARAMETERS)}


def canonical_parameter(name: str, *, control: bool = False) -> str:
    """Canonical parameter for a name or alias (``cr`` -> ``adjustable_damping``).

    Case, surrounding blanks and ``-`` for ``_`` do not matter
    (``Sprung-Mass`` is ``sprung_mass``). Known: ``tau`` and the car's
    parameters; with ``control=True`` also the control laws' parameters
    (aliases ``csky``, ``cgnd``, ``cmin``, ``cmax``).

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


def parameter(name: str) -> Parameter:
    """The :class:`Parameter` of a name or alias, control-law parameters included."""
    return _BY_NAME[canonical_parameter(name, control=True)]
