"""Names and units of the quarter car's outputs and states: the one place they are defined.

Every table, CSV header, JSON ``units`` block, figure label and report row
takes them from here.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "Quantity",
    "OUTPUTS",
    "OUTPUT_NAMES",
    "OUTPUT_UNITS",
    "STATES",
    "STATE_NAMES",
    "SIGNALS",
    "quantity",
]


@dataclass(frozen=True)
class Quantity:
    """A named signal with its unit.

    Attributes
    ----------
    name : str
        Identifier used in results, JSON and CSV (``body_acceleration``).
    unit : str
        ASCII unit for text output and JSON (``m/s^2``).
    title : str
        Words for tables and figures (``body acceleration``).
    pretty_unit : str
        Unicode unit for the report and figures (``m/s²``).
    csv_unit : str
        Unit as a CSV header suffix (``m_s2``: header ``body_acceleration_m_s2``).
    symbol : str
        The paper's symbol.
    """

    name: str
    unit: str
    title: str
    pretty_unit: str
    csv_unit: str
    symbol: str = ""

    @property
    def csv_header(self) -> str:
        """``name_unit`` column header."""
        return f"{self.name}_{self.csv_unit}"


#: The three performance outputs of section 4 of the paper, in the order of
#: :func:`~delaysusp.model.quarter_car.quarter_car_dde`'s ``C`` rows.
OUTPUTS: tuple[Quantity, ...] = (
    Quantity("body_acceleration", "m/s^2", "body acceleration", "m/s²", "m_s2", "z2''"),
    Quantity("suspension_travel", "m", "suspension travel", "m", "m", "z2 - z1"),
    Quantity("tire_load", "N", "dynamic tire load", "N", "N", "k1 (z1 - q)"),
)
OUTPUT_NAMES: tuple[str, ...] = tuple(q.name for q in OUTPUTS)
#: Output name -> ASCII unit.
OUTPUT_UNITS: dict[str, str] = {q.name: q.unit for q in OUTPUTS}

#: State vector ``(z1, z2, z1', z2')`` of eq. (1).
STATES: tuple[Quantity, ...] = (
    Quantity("z1", "m", "wheel displacement", "m", "m", "z1"),
    Quantity("z2", "m", "body displacement", "m", "m", "z2"),
    Quantity("z1_dot", "m/s", "wheel velocity", "m/s", "m_s", "z1'"),
    Quantity("z2_dot", "m/s", "body velocity", "m/s", "m_s", "z2'"),
)
STATE_NAMES: tuple[str, ...] = tuple(q.name for q in STATES)

ROAD = Quantity("road_displacement", "m", "road displacement", "m", "m", "q")

#: Every sampled signal of a simulation, in CSV column order.
SIGNALS: tuple[Quantity, ...] = (*OUTPUTS, ROAD, *STATES)

_BY_NAME = {q.name: q for q in SIGNALS}


def quantity(name: str) -> Quantity:
    """The :class:`Quantity` called ``name``; ``ValueError`` names the known ones."""
    try:
        return _BY_NAME[name]
    except KeyError:
        raise ValueError(f"unknown signal {name!r}; known: {', '.join(_BY_NAME)}") from None
