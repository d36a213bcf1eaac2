"""Tables: simulation series, frequency responses, charts, sweeps and crossing tables as :class:`pandas.DataFrame`.

Each frame's columns are the result's own names (``body_acceleration``,
``unstable_roots``, ``rms_body_acceleration``), the index is its axis (time
``t`` [s], ``frequency_hz`` [Hz], or the two grid axes as a MultiIndex, x
outer and y inner as in the CSV files), and ``DataFrame.attrs["units"]``
maps each column and index level to its SI unit.

pandas comes with the ``xarray`` extra (``pip install 'delaysusp[xarray]'``)
and is imported when :func:`to_dataframe` is called.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from ._extras import require
from ._results import Kind, convert

if TYPE_CHECKING:
    import pandas as pd

    from ..analysis.chart import StabilityChart
    from ..analysis.delay_map import DelayMap
    from ..analysis.model_chart import ModelChart
    from ..analysis.response import FrequencyResponse
    from ..analysis.stability import StabilityAnalysis
    from ..simulation.simulate import SimulationResult
    from ..simulation.system import SystemResult
    from ..studies.sweep import SweepResult

__all__ = ["to_dataframe"]

Table = Literal["switches", "crossings"]


def _pd() -> Any:
    return require("pandas", "xarray", "to_dataframe")


def to_dataframe(
    result: SimulationResult
    | SystemResult
    | FrequencyResponse
    | StabilityChart
    | ModelChart
    | DelayMap
    | SweepResult
    | StabilityAnalysis,
    *,
    table: Table = "switches",
) -> pd.DataFrame:
    """A delaysusp result as a :class:`pandas.DataFrame`.

    Parameters
    ----------
    result : SimulationResult, SystemResult, FrequencyResponse, StabilityChart, ModelChart, DelayMap, SweepResult or StabilityAnalysis
        * a simulation with series: index ``t`` [s], one column per signal
          (a system's outputs, states and ``road_displacement``);
        * a frequency response: index ``frequency_hz`` [Hz], one complex
          column per output (the exact delayed gain);
        * a chart or delay map: MultiIndex of its two axes (x outer, y inner,
          the rows of its CSV), column ``unstable_roots``;
        * a sweep: MultiIndex of its two axes, the columns of
          :data:`~delaysusp.simulation.simulate.INDEX_COLUMNS` (a vehicle's: its
          :attr:`~delaysusp.studies.sweep.SweepSpec.index_columns`; NaN where not computed);
        * a delay stability analysis: its stability switches (``tau`` [s],
          ``omega`` [rad/s], ``direction``, ``unstable_roots_after``) or, with
          ``table="crossings"``, its crossings (``omega``, ``theta``, ``direction``,
          first delay ``tau0`` [s], number of delays listed).
    table : {"switches", "crossings"}
        Which table of a stability analysis.

    Returns
    -------
    pandas.DataFrame
        ``attrs["units"]``: unit of each column and index level.

    Raises
    ------
    ImportError
        pandas is not installed (the message names the extra).
    TypeError
        Another kind of object (the types of :data:`~delaysusp.interop._results.RESULT_TYPES`).
    """
    converters: dict[Kind, Any] = {
        "simulation": _simulation,
        "frequency": _frequency,
        "chart": _chart,
        "delay_map": _delay_map,
        "sweep": _sweep,
        "analysis": lambda analysis: _analysis(analysis, table),
    }
    return convert(result, converters, "to_dataframe")


def _frame(pd: Any, columns: dict[str, Any], index: Any, units: dict[str, str]) -> Any:
    df = pd.DataFrame(columns, index=index)
    df.attrs["units"] = units
    return df


def _simulation(result: SimulationResult | SystemResult) -> Any:
    from ..model.outputs import quantity
    from ..simulation.simulate import SimulationResult

    pd = _pd()
    if result.t.size == 0:
        raise ValueError("the simulation kept no series: simulate with output_series=True")
    if isinstance(result, SimulationResult):
        columns = dict(result.signals)
        units = {k: quantity(k).unit for k in columns}
    else:
        columns = {**result.signals, **result.states, "road_displacement": result.road_displacement}
        units = {"road_displacement": "m"}
    index = pd.Index(result.t, name="t")
    return _frame(pd, columns, index, {"t": "s", **units})


def _frequency(fr: FrequencyResponse) -> Any:
    pd = _pd()
    index = pd.Index(np.asarray(fr.frequencies_hz, dtype=float), name="frequency_hz")
    df = _frame(pd, dict(fr.responses), index, {"frequency_hz": "Hz"})
    df.attrs.update(tau=fr.tau, stable=fr.stable, delays=dict(fr.delays))
    return df


def _grid_index(pd: Any, xname: str, xvals: np.ndarray, yname: str, yvals: np.ndarray) -> Any:
    """(x, y) for every cell, x outer and y inner (the CSV's row order)."""
    return pd.MultiIndex.from_product([xvals, yvals], names=[xname, yname])


def _chart(chart: StabilityChart | ModelChart) -> Any:
    pd = _pd()
    index = _grid_index(pd, chart.x.name, chart.x.values, chart.y.name, chart.y.values)
    counts = np.asarray(chart.unstable_roots).T.reshape(-1)  # stored (y, x): transpose to x outer
    units = {chart.x.name: chart.x.unit, chart.y.name: chart.y.unit, "unstable_roots": "1"}
    return _frame(pd, {"unstable_roots": counts}, index, units)


def _delay_map(m: DelayMap) -> Any:
    pd = _pd()
    n1, n2 = m.names
    index = _grid_index(pd, n1, np.asarray(m.tau1), n2, np.asarray(m.tau2))
    counts = np.asarray(m.counts).T.reshape(-1)
    return _frame(pd, {"unstable_roots": counts}, index, {n1: "s", n2: "s", "unstable_roots": "1"})


def _sweep(result: SweepResult) -> Any:
    pd = _pd()
    spec = result.spec
    x, y = spec.x, spec.y
    index = _grid_index(pd, x.name, x.values, y.name, y.values)
    columns = {
        c: np.asarray(result.values[c], dtype=float).reshape(-1) for c in spec.index_columns
    }  # the quarter car's INDEX_COLUMNS, or a vehicle's indices by output
    units = {x.name: x.unit, y.name: y.unit, **spec.index_units}
    return _frame(pd, columns, index, units)


def _analysis(analysis: StabilityAnalysis, table: Table) -> Any:
    pd = _pd()
    if table == "switches":
        rows = [s.to_dict() for s in analysis.switches]
        columns = ["tau", "omega", "direction", "unstable_roots_after"]
        units = {"tau": "s", "omega": "rad/s", "direction": "1", "unstable_roots_after": "1"}
    elif table == "crossings":
        rows = [
            {
                "omega": c.omega,
                "theta": c.theta,
                "direction": c.direction,
                "tau0": c.delays[0] if c.delays else np.nan,
                "delays_listed": len(c.delays),
                "repeated": c.repeated,
            }
            for c in analysis.crossings
        ]
        columns = ["omega", "theta", "direction", "tau0", "delays_listed", "repeated"]
        units = {"omega": "rad/s", "theta": "rad", "direction": "1", "tau0": "s"}
        units.update(delays_listed="1", repeated="0/1")
    else:
        raise ValueError(f"table must be 'switches' or 'crossings', got {table!r}")
    df = pd.DataFrame(rows, columns=columns)
    df.attrs["units"] = units
    df.attrs["critical_delay"] = analysis.critical_delay
    return df
