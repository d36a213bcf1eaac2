"""Labelled arrays: stability charts, delay maps, sweeps, simulations and responses as :class:`xarray.Dataset`.

Each grid becomes a Dataset whose dimensions are named after its axes (``cr``,
``tau``, ``tau_front``; ``t`` for a simulation), whose coordinates carry their
``units`` (SI, ASCII as in the CSV and JSON) and ``long_name``, and whose
variables carry theirs. Attributes are numbers and strings only (nested
results as JSON text), so :meth:`xarray.Dataset.to_netcdf` writes every
Dataset here, with the scipy engine too (netCDF 3, no netCDF library needed).

* :func:`to_xarray`: a :class:`~delaysusp.analysis.chart.StabilityChart`,
  :class:`~delaysusp.analysis.model_chart.ModelChart`,
  :class:`~delaysusp.analysis.delay_map.DelayMap`,
  :class:`~delaysusp.studies.sweep.SweepResult`, a sweep CSV file (with its
  ``.meta.json`` sidecar, :mod:`delaysusp.studies.sweep_io`), a simulation or
  a :class:`~delaysusp.analysis.response.FrequencyResponse`.

xarray is an optional extra (``pip install 'delaysusp[xarray]'``), imported
when :func:`to_xarray` is called.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .._util.jsonclean import clean_json
from ._extras import require
from ._results import Kind, convert

if TYPE_CHECKING:
    import xarray as xr

    from ..analysis.chart import StabilityChart
    from ..analysis.delay_map import DelayMap
    from ..analysis.model_chart import ModelChart
    from ..analysis.response import FrequencyResponse
    from ..model.axes import Axis
    from ..simulation.simulate import SimulationResult
    from ..simulation.system import SystemResult
    from ..studies.sweep import SweepResult

__all__ = ["to_xarray", "read_sweep_dataset", "netcdf_attrs"]

#: What a chart cell counts.
_COUNT_ATTRS = {"units": "1", "long_name": "characteristic roots with Re s > 0"}


def _xr() -> Any:
    return require("xarray", "xarray", "to_xarray")


def netcdf_attrs(values: Mapping[str, Any]) -> dict[str, str | int | float]:
    """Attributes netCDF stores: numbers and strings as they are, bool as 0/1, others as JSON text.

    ``None`` entries are left out (netCDF has no null attribute).
    """
    out: dict[str, str | int | float] = {}
    for key, value in values.items():
        if value is None:
            continue
        if isinstance(value, bool | np.bool_):
            out[key] = int(value)
        elif isinstance(value, int | float | str | np.integer | np.floating):
            out[key] = value.item() if isinstance(value, np.generic) else value
        else:
            out[key] = json.dumps(clean_json(value))
    return out


def _split_unit(text: str) -> dict[str, str]:
    """``"m/s^2 (ISO 2631-1 W_k)"`` -> units ``m/s^2``, comment ``ISO 2631-1 W_k``."""
    unit, _, note = text.partition(" (")
    return {"units": unit, "comment": note.rstrip(")")} if note else {"units": unit}


def _axis_coord(axis: Axis) -> tuple[str, np.ndarray, dict[str, str]]:
    from ..model.parameters import parameter

    if axis.definition is not None:
        words = axis.definition.description
    else:
        try:
            words = parameter(axis.parameter).description
        except ValueError:
            words = axis.parameter
    attrs = {"units": axis.unit, "long_name": words, "parameter": axis.parameter}
    return axis.name, axis.values, attrs


def to_xarray(
    result: StabilityChart
    | ModelChart
    | DelayMap
    | SweepResult
    | SimulationResult
    | SystemResult
    | FrequencyResponse
    | str
    | Path,
) -> xr.Dataset:
    """A delaysusp grid or simulation as an :class:`xarray.Dataset`.

    Parameters
    ----------
    result : StabilityChart, ModelChart, DelayMap, SweepResult, path, SimulationResult, SystemResult or FrequencyResponse
        A chart (dimensions ``(y, x)`` named after its axes, variables
        ``unstable_roots`` and ``stable``; for a chart against the delay also
        ``delay_independent`` and, for the quarter car, the crossings
        ``crossing_omega`` [rad/s], ``crossing_theta`` [rad] and
        ``crossing_direction`` along ``(other axis, crossing)``); a delay map
        (dimensions ``(tau2 name, tau1 name)`` [s], ``unstable_roots`` and the
        crossing curves along ``curve_point``, copies separated by NaN); a
        sweep (dimensions ``(x, y)``, one variable per index column of
        :data:`~delaysusp.simulation.simulate.INDEX_COLUMNS` with its unit, NaN
        where not computed); the path of a sweep CSV
        (:func:`read_sweep_dataset`); a simulation with series (dimension
        ``t`` [s], one variable per signal); a frequency response (dimension
        ``frequency_hz`` [Hz], per output its gain ``|H|`` and unwrapped phase
        ``<output>_phase_deg`` [deg], the keys of its ``to_dict()``: netCDF
        has no complex numbers).

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    ImportError
        xarray is not installed (the message names the extra).
    TypeError
        Another kind of object.
    """
    if isinstance(result, str | Path):
        return read_sweep_dataset(result)
    converters: dict[Kind, Any] = {
        "chart": _chart,
        "delay_map": _delay_map,
        "sweep": _sweep,
        "simulation": _simulation,
        "frequency": _frequency,
    }
    return convert(result, converters, "to_xarray", also="sweep CSV path")


def _chart(chart: StabilityChart | ModelChart) -> xr.Dataset:
    from ..analysis.chart import StabilityChart

    xr = _xr()
    xname, xvals, xattrs = _axis_coord(chart.x)
    yname, yvals, yattrs = _axis_coord(chart.y)
    dims = (yname, xname)
    data: dict[str, Any] = {
        "unstable_roots": (dims, np.asarray(chart.unstable_roots), _COUNT_ATTRS),
        "stable": (dims, np.asarray(chart.stable), {"long_name": "no root with Re s > 0"}),
    }
    other = chart.other_axis
    if other is not None and chart.delay_independent is not None:
        data["delay_independent"] = (
            (other.name,),
            np.asarray(chart.delay_independent, dtype=bool),
            {"long_name": "stable for every delay"},
        )
    if other is not None and chart.crossing_omega is not None:
        cdims = (other.name, "crossing")
        data["crossing_omega"] = (cdims, chart.crossing_omega, {"units": "rad/s"})
        if chart.crossing_theta is not None:
            data["crossing_theta"] = (cdims, chart.crossing_theta, {"units": "rad"})
        if chart.crossing_direction is not None:
            data["crossing_direction"] = (
                cdims,
                chart.crossing_direction,
                {"units": "1", "long_name": "+1 into the right half plane, -1 back"},
            )
    summary = chart.to_dict()
    attrs: dict[str, Any] = {
        "title": "delaysusp stability chart",
        "tau": chart.tau,
        "seconds": chart.seconds,
        "spot_checks": summary["spot_checks"],
        "spot_check_mismatches": len(chart.spot_check_mismatches),
    }
    if isinstance(chart, StabilityChart):
        attrs["fallback_cells"] = chart.fallback_cells
        attrs["delay_independent_cr"] = summary["delay_independent_cr"]
        attrs.update({f"model_{k}": v for k, v in chart.car.to_dict().items()})
    else:
        attrs["analyses"] = chart.analyses
    coords = {xname: (xname, xvals, xattrs), yname: (yname, yvals, yattrs)}
    return xr.Dataset(data, coords=coords, attrs=netcdf_attrs(attrs))


def _curve_points(m: DelayMap) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every curve copy one after the other, a NaN point between two copies (for drawing)."""
    parts: list[list[np.ndarray]] = [[], [], []]
    for k, c in enumerate(m.curves):
        for part, values in zip(parts, (c.tau1, c.tau2, c.omega), strict=True):
            if k:
                part.append(np.array([math.nan]))
            part.append(np.asarray(values, dtype=float))
    t1, t2, om = (np.concatenate(p) if p else np.zeros(0) for p in parts)
    return t1, t2, om


def _delay_map(m: DelayMap) -> xr.Dataset:
    xr = _xr()
    n1, n2 = m.names
    t1, t2, om = _curve_points(m)
    cdim = ("curve_point",)
    data = {
        "unstable_roots": ((n2, n1), np.asarray(m.counts), _COUNT_ATTRS),
        "stable": ((n2, n1), np.asarray(m.stable), {"long_name": "no root with Re s > 0"}),
        "curve_" + n1: (cdim, t1, {"units": "s", "long_name": f"crossing curve, {n1}"}),
        "curve_" + n2: (cdim, t2, {"units": "s", "long_name": f"crossing curve, {n2}"}),
        "curve_omega": (cdim, om, {"units": "rad/s", "long_name": "crossing frequency"}),
    }
    coords = {
        n1: (n1, np.asarray(m.tau1, dtype=float), {"units": "s", "long_name": f"delay {n1}"}),
        n2: (n2, np.asarray(m.tau2, dtype=float), {"units": "s", "long_name": f"delay {n2}"}),
    }
    attrs = {
        "title": "delaysusp delay map",
        "zero_delay_unstable": m.zero_delay_unstable,
        "row_crossings": m.row_crossings,
        "max_residual": m.max_residual,
        "phi_samples": m.phi_samples,
        "curve_copies": len(m.curves),
        "spot_checks": [c.to_dict() for c in m.spot_checks],
        "spot_check_mismatches": len(m.spot_check_mismatches),
        "seconds": m.seconds,
    }
    return xr.Dataset(data, coords=coords, attrs=netcdf_attrs(attrs))


def _index_variables(
    dims: tuple[str, str], values: Mapping[str, np.ndarray], units: Mapping[str, str]
) -> dict[str, tuple[tuple[str, str], np.ndarray, dict[str, str]]]:
    """One variable per index column (the keys of ``units``: the quarter car's
    INDEX_COLUMNS or a vehicle's indices by output), with its unit."""
    return {
        c: (dims, np.asarray(values[c], dtype=float), _split_unit(unit))
        for c, unit in units.items()
    }


def _spec_attrs(spec: Mapping[str, Any]) -> dict[str, Any]:
    attrs: dict[str, Any] = {"title": "delaysusp sweep"}
    for key in ("duration_s", "tau_s", "dt_s", "state_bound", "law", "road"):
        attrs[key] = spec.get(key)
    attrs.update({f"model_{k}": v for k, v in (spec.get("model") or {}).items()})
    return attrs


def _sweep(result: SweepResult) -> xr.Dataset:
    xr = _xr()
    spec = result.spec
    xname, xvals, xattrs = _axis_coord(spec.x)
    yname, yvals, yattrs = _axis_coord(spec.y)
    data = _index_variables((xname, yname), result.values, spec.index_units)
    attrs = _spec_attrs(spec.to_dict())
    attrs.update(
        computed=result.computed,
        reused=result.reused,
        complete=result.complete,
        executor=result.executor,
        path=result.path,
    )
    coords = {xname: (xname, xvals, xattrs), yname: (yname, yvals, yattrs)}
    return xr.Dataset(data, coords=coords, attrs=netcdf_attrs(attrs))


def _meta_axis(meta: Mapping[str, Any], which: str) -> tuple[str, np.ndarray, dict[str, str]]:
    axis = meta[which]
    # the grid of Axis.values: numpy.linspace of start, stop, count (both ends included)
    values = np.linspace(float(axis["start"]), float(axis["stop"]), int(axis["count"]))
    attrs = {"units": str(axis.get("unit", "")), "parameter": str(axis.get("parameter", ""))}
    return str(axis["name"]), values, attrs


def read_sweep_dataset(path: str | Path) -> xr.Dataset:
    """A sweep CSV on its grid as an :class:`xarray.Dataset` (as :func:`to_xarray` of the result).

    The grid, units and case come from the sidecar ``FILE.meta.json`` written
    with the CSV (:func:`delaysusp.studies.sweep_io.meta_path`); rows are
    matched to grid points by their exact axis values (the file stores
    ``repr`` of each), points not (yet) computed are NaN, a torn last line
    (a killed sweep) is ignored and a point written twice keeps its first row,
    as :func:`delaysusp.studies.sweep.read_sweep` does.

    Raises
    ------
    FileNotFoundError
        No CSV or no sidecar (the sidecar holds the grid).
    ValueError
        A header or a row that is not this sweep's.
    """
    from ..simulation.simulate import INDEX_COLUMNS, INDEX_UNITS
    from ..studies.sweep_io import meta_path, parse_row

    xr = _xr()
    path = Path(path)
    mp = meta_path(path)
    if not mp.exists():
        raise FileNotFoundError(f"{mp} not found: the sweep's sidecar holds its grid and units")
    meta = json.loads(mp.read_text(encoding="utf-8"))
    xname, xvals, xattrs = _meta_axis(meta, "x")
    yname, yvals, yattrs = _meta_axis(meta, "y")
    # the sidecar's columns and units (a vehicle's indices by output), else the quarter car's
    header = [str(c) for c in meta.get("columns") or [xname, yname, *INDEX_COLUMNS]]
    units = {c: str(u) for c, u in (meta.get("units") or INDEX_UNITS).items()}
    columns = header[2:]
    data = path.read_bytes()
    lines = data[: data.rfind(b"\n") + 1].decode("utf-8").splitlines()  # drop a torn last line
    if lines and lines[0].split(",") != header:
        raise ValueError(f"{path}: header {lines[0]!r} is not this sweep's ({','.join(header)})")
    xi = {float(v): i for i, v in enumerate(xvals)}
    yi = {float(v): j for j, v in enumerate(yvals)}
    values = {c: np.full((xvals.size, yvals.size), math.nan) for c in columns}
    seen = np.zeros((xvals.size, yvals.size), dtype=bool)
    for n, line in enumerate(lines[1:], start=2):
        parts = line.split(",")
        if len(parts) != len(header):
            raise ValueError(f"{path}:{n}: expected {len(header)} fields, got {len(parts)}")
        i, j = xi.get(float(parts[0])), yi.get(float(parts[1]))
        if i is None or j is None:
            raise ValueError(f"{path}:{n}: point ({parts[0]}, {parts[1]}) is not on the grid")
        if seen[i, j]:
            continue
        seen[i, j] = True
        for c, v in parse_row(parts[2:], columns).items():
            values[c][i, j] = math.nan if v is None else float(v)
    ds_vars = _index_variables((xname, yname), values, {c: units.get(c, "") for c in columns})
    attrs = _spec_attrs(meta)
    attrs.update(path=str(path), reused=int(seen.sum()), complete=bool(seen.all()))
    coords = {xname: (xname, xvals, xattrs), yname: (yname, yvals, yattrs)}
    return xr.Dataset(ds_vars, coords=coords, attrs=netcdf_attrs(attrs))


def _simulation(result: SimulationResult | SystemResult) -> xr.Dataset:
    from ..model.outputs import quantity
    from ..simulation.simulate import SimulationResult

    xr = _xr()
    if result.t.size == 0:
        raise ValueError("the simulation kept no series: simulate with output_series=True")
    data: dict[str, Any] = {}
    if isinstance(result, SimulationResult):
        for k, v in result.signals.items():
            q = quantity(k)
            data[k] = (("t",), v, {"units": q.unit, "long_name": q.title})
        attrs: dict[str, Any] = {"tau": result.tau, **result.indices()}
        if result.car is not None:
            attrs.update({f"model_{k}": v for k, v in result.car.to_dict().items()})
    else:
        for k, v in {**result.signals, **result.states}.items():
            data[k] = (("t",), v, {})
        data["road_displacement"] = (("t",), result.road_displacement, {"units": "m"})
        attrs = {**{f"delay_{k}": v for k, v in result.delays.items()}, **result.indices()}
    if result.road is not None:
        attrs["road"] = result.road.to_dict()
    attrs.update(title="delaysusp simulation", duration=result.duration)
    coords = {"t": ("t", result.t, {"units": "s", "long_name": "time"})}
    return xr.Dataset(data, coords=coords, attrs=netcdf_attrs(attrs))


def _frequency(fr: FrequencyResponse) -> xr.Dataset:
    from ..model.outputs import OUTPUT_UNITS

    xr = _xr()
    data: dict[str, Any] = {}
    for name in fr.responses:
        unit = OUTPUT_UNITS.get(name)
        gain_attrs = {"long_name": f"gain |H| of {name} per road displacement"}
        if unit is not None:  # the quarter car's outputs, per metre of road (the input)
            gain_attrs["units"] = (f"({unit})" if "/" in unit else unit) + "/m"
        data[name] = (("frequency_hz",), fr.gain(name), gain_attrs)
        data[name + "_phase_deg"] = (("frequency_hz",), fr.phase_deg(name), {"units": "deg"})
    attrs: dict[str, Any] = {
        "title": "delaysusp exact delayed frequency response",
        "tau": fr.tau,
        "stable": fr.stable,
        **{f"delay_{k}": v for k, v in fr.delays.items()},
    }
    f = np.asarray(fr.frequencies_hz, dtype=float)
    coords = {"frequency_hz": ("frequency_hz", f, {"units": "Hz", "long_name": "frequency"})}
    return xr.Dataset(data, coords=coords, attrs=netcdf_attrs(attrs))
