"""The result types the interop functions take: one table, one dispatch.

:data:`RESULT_TYPES` names each result class by module and class name and
gives its *kind* (``"chart"``, ``"sweep"``, ...); :func:`to_dataframe`,
:func:`to_xarray` and :func:`to_control` each map the kinds they convert to a
function (:func:`convert`). A class is looked up in ``sys.modules`` only: an
object is an instance of a class only once that class's module is imported,
so the dispatch imports nothing (``import delaysusp`` stays light).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Collection, Mapping
from typing import Any, Literal

__all__ = ["RESULT_TYPES", "Kind", "result_kind", "convert", "type_names"]

Kind = Literal["chart", "delay_map", "sweep", "simulation", "frequency", "analysis"]

#: ``(module, class, kind)`` of every result the interop functions know, in the order
#: their names are listed in a refusal.
RESULT_TYPES: tuple[tuple[str, str, Kind], ...] = (
    ("delaysusp.simulation.simulate", "SimulationResult", "simulation"),
    ("delaysusp.simulation.system", "SystemResult", "simulation"),
    ("delaysusp.analysis.response", "FrequencyResponse", "frequency"),
    ("delaysusp.analysis.chart", "StabilityChart", "chart"),
    ("delaysusp.analysis.model_chart", "ModelChart", "chart"),
    ("delaysusp.analysis.delay_map", "DelayMap", "delay_map"),
    ("delaysusp.studies.sweep", "SweepResult", "sweep"),
    ("delaysusp.analysis.stability", "StabilityAnalysis", "analysis"),
)


def result_kind(result: object) -> Kind | None:
    """The kind of ``result`` in :data:`RESULT_TYPES`, or None."""
    for module, name, kind in RESULT_TYPES:
        mod = sys.modules.get(module)
        cls = getattr(mod, name, None) if mod is not None else None
        if cls is not None and isinstance(result, cls):
            return kind
    return None


def type_names(kinds: Collection[str]) -> str:
    """The class names of ``kinds``, in table order: ``"A, B or C"``."""
    names = [name for _, name, kind in RESULT_TYPES if kind in kinds]
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]


def convert(
    result: object,
    converters: Mapping[Kind, Callable[[Any], Any]],
    function: str,
    *,
    also: str = "",
) -> Any:
    """``converters[kind](result)`` for the kind of ``result``.

    Raises
    ------
    TypeError
        ``result`` is of no kind in ``converters``: one line naming the types
        ``function`` takes (and ``also``, for inputs outside the table).
    """
    kind = result_kind(result)
    if kind is not None and kind in converters:
        return converters[kind](result)
    names = type_names(converters)
    if also:
        names = names.replace(" or ", ", ") + f" or {also}"
    raise TypeError(f"{function} takes a {names}, got {type(result).__name__}")
