"""The explorer's stability chart: its axes, its grid and the cache that keeps it while the point moves.

The chart over the two chosen axes is the library's
(:func:`~delaysusp.analysis.chart.stability_chart`, the closed form on the whole
grid, for the paper's quarter car; :func:`~delaysusp.analysis.model_chart.model_stability_chart`,
one exact analysis per parameter value or cell, for the other presets, on a
grid sized to about :data:`MODEL_CHART_BUDGET_S`). :class:`ChartCache` keeps
the last chart while only the values on its axes change (a move along the
axes, a click on the chart): its key is everything else the chart depends on.
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING

from ..analysis.batched import one_blas_thread
from ..model.axes import Axis

if TYPE_CHECKING:
    from .state import ExploreState

__all__ = [
    "ChartCache",
    "chart_axes",
    "QUARTER_CHART_POINTS",
    "MODEL_CHART_BUDGET_S",
    "MODEL_CHART_POINTS",
]

#: Cells of the quarter car's chart per axis (closed form: milliseconds for the whole grid).
QUARTER_CHART_POINTS = 161
#: A preset's chart: one exact analysis per parameter value (or per cell); it may take
#: about this long [s], then the grid is coarser.
MODEL_CHART_BUDGET_S = 2.0
#: A preset's chart points per parameter axis when none was drawn yet (the TOML file's).
MODEL_CHART_POINTS = 21


def chart_axes(state: ExploreState, points: int | None = None) -> tuple[Axis, Axis]:
    """The chart's axes over the fields' ranges (``points`` per parameter axis)."""
    n = QUARTER_CHART_POINTS if points is None else points
    axes = []
    for name in (state.x, state.y):
        f = state.fields[name]
        if name == "tau":
            count = QUARTER_CHART_POINTS if not state.is_quarter_car else n
            axes.append(Axis("tau", "tau", 0.0, state.tau_max, count))
        else:
            definition = None if state.is_quarter_car else f.parameter
            axes.append(Axis(name, name, f.start, f.end, n, definition=definition))
    return axes[0], axes[1]


class ChartCache:
    """The last chart of a state, kept while only the values on its axes change."""

    def __init__(self) -> None:
        self._key: tuple | None = None
        self._chart = None

    @staticmethod
    def key(state: ExploreState) -> tuple:
        """Everything the chart depends on but the values on its axes."""
        axes = (state.x, state.y)
        fixed = tuple(sorted((k, v) for k, v in state.values.items() if k not in axes))
        tau = None if "tau" in axes else state.tau
        ranges = tuple((state.fields[n].start, state.fields[n].end) for n in axes)
        return (state.model, fixed, state.x, state.y, state.tau_max, tau, ranges)

    def chart(self, state: ExploreState):
        """The chart of ``state``: the kept one if its key is unchanged, else computed."""
        key = self.key(state)
        if key == self._key and self._chart is not None:
            return self._chart
        with one_blas_thread():
            chart = _compute(state)
        self._key, self._chart = key, chart
        return chart

    def written_axes(self, state: ExploreState) -> tuple[Axis, Axis]:
        """The axes of the chart on the page (a preset's grid depends on its analysis time)."""
        if self._chart is not None and self._key == self.key(state):
            return self._chart.x, self._chart.y
        return chart_axes(state, None if state.is_quarter_car else MODEL_CHART_POINTS)


def _compute(state: ExploreState):
    tau = None if "tau" in (state.x, state.y) else state.tau
    if state.is_quarter_car:
        from ..analysis.chart import stability_chart
        from ..model.quarter_car import QuarterCar

        x, y = chart_axes(state)
        return stability_chart(x, y, QuarterCar(**state.values), tau=tau, spot_checks=0)
    from ..analysis.model_chart import model_stability_chart
    from ..model.vehicle import preset

    values, model = dict(state.values), state.model
    return model_stability_chart(
        lambda changed: preset(model, **{**values, **changed}).dde,
        *chart_axes(state, _model_chart_points(state)),
        tau=tau,
        spot_checks=0,
    )


def _model_chart_points(state: ExploreState) -> int:
    """Points per parameter axis so that the exact analyses take about the budget."""
    from ..analysis.dde_stability import analyze_dde_stability

    start = time.perf_counter()
    analyze_dde_stability(state.dde(), state.tau_max)  # timed afresh: not the state's cached one
    one = max(time.perf_counter() - start, 1e-4)
    analyses = MODEL_CHART_BUDGET_S / one
    if "tau" not in (state.x, state.y):
        analyses = math.sqrt(analyses)
    return int(min(max(analyses, 5), 41))
