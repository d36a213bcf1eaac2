"""The numbers on the explorer's page: each one's slider range and step, and how it is written.

Plain data and formatting: the state (:mod:`.state`) checks values against
each :class:`Field`'s parameter, the page (:mod:`.app`) draws the sliders.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..model.parameters import Parameter

__all__ = ["Field", "ExploreInputError", "field_for", "nice_step", "format_value"]


class ExploreInputError(ValueError):
    """A value the page cannot take: the message names it and what is allowed."""


@dataclass(frozen=True)
class Field:
    """One number on the page: a model parameter or the delay.

    Attributes
    ----------
    parameter : Parameter
        Name, symbol, unit, meaning and allowed range.
    start, end : float
        The slider's range [unit] (inside the allowed range).
    step : float
        The slider's step [unit]; values set by a click on the chart are rounded to it.
    """

    parameter: Parameter
    start: float
    end: float
    step: float

    @property
    def name(self) -> str:
        return self.parameter.name

    @property
    def label(self) -> str:
        p = self.parameter
        return f"{p.symbol}, {p.description} [{p.unit}]"


def nice_step(span: float) -> float:
    """A power of ten near ``span / 1000``: the slider resolution."""
    return 10.0 ** math.floor(math.log10(span / 1000.0)) if span > 0 else 1.0


def field_for(p: Parameter, default: float) -> Field:
    """Slider range around a default: dampings from 0, the rest from a quarter to 3 times."""
    if p.unit == "N*s/m":
        lo, hi = 0.0, max(3.0 * default, 3000.0)
    else:
        lo, hi = default / 4.0, default * 3.0
    lo, hi = max(lo, p.minimum), min(hi, p.maximum)
    return Field(p, lo, hi, nice_step(hi - lo))


def format_value(value: float) -> str:
    """A value as the page and the TOML file write it (10 significant digits)."""
    return f"{value:.10g}"
