"""The one table of result types behind ``to_dataframe``, ``to_xarray`` and ``to_control``.

* Every row of ``RESULT_TYPES`` names a class that exists, and each interop
  function dispatches through the table (no ``isinstance`` chain of its own).
* An object of another type is refused with one line naming the types taken.
* A vehicle sweep (its indices named by output, not the quarter car's
  ``INDEX_COLUMNS``) converts too: its values equal the CSV rows (read by pandas)
  and a ride of the plant at one point (computed apart from the sweep).
"""

from __future__ import annotations

import ast
import importlib
import inspect
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_array_equal

import delaysusp as ds
from delaysusp.interop import _results
from delaysusp.model.axes import parse_axis
from delaysusp.model.control_laws import Skyhook
from delaysusp.model.roads import SpeedBump
from delaysusp.studies.vehicle_control import VehiclePlant, ride_indices

xr = pytest.importorskip("xarray")
pd = pytest.importorskip("pandas")

INTEROP = Path(_results.__file__).parent


@pytest.mark.parametrize(("module", "name", "kind"), _results.RESULT_TYPES)
def test_every_row_names_a_class(module, name, kind):
    cls = getattr(importlib.import_module(module), name)
    assert inspect.isclass(cls)
    assert kind in _results.Kind.__args__


@pytest.mark.parametrize("module", ["pandas.py", "xarray.py", "control.py"])
def test_the_public_functions_dispatch_through_the_table(module):
    """No ``isinstance(result, ...)`` in a public function: the table decides."""
    tree = ast.parse((INTEROP / module).read_text())
    for fn in tree.body:
        if isinstance(fn, ast.FunctionDef) and not fn.name.startswith("_"):
            for node in ast.walk(fn):
                if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "isinstance":
                    first, second = node.args
                    if ast.unparse(second) == "str | Path":  # a sweep CSV: not a result type
                        continue
                    assert not (isinstance(first, ast.Name) and first.id == "result"), (
                        f"{module}:{fn.name} line {node.lineno}"
                    )


@pytest.mark.parametrize(
    ("call", "names"),
    [
        (ds.to_dataframe, "SimulationResult, SystemResult, FrequencyResponse, StabilityChart, "
         "ModelChart, DelayMap, SweepResult or StabilityAnalysis"),
        (ds.to_xarray, "SimulationResult, SystemResult, FrequencyResponse, StabilityChart, "
         "ModelChart, DelayMap, SweepResult or sweep CSV path"),
        (ds.to_control, "SimulationResult, SystemResult or FrequencyResponse"),
    ],
)  # fmt: skip
def test_another_type_is_refused_naming_the_types_taken(call, names):
    with pytest.raises(TypeError) as info:
        call({"a": 1})
    assert str(info.value) == f"{call.__name__} takes a {names}, got dict"


def test_result_kind():
    assert _results.result_kind(3) is None
    run = ds.simulate(ds.PAPER_TABLE2, 0.01, SpeedBump(), 0.2)
    assert _results.result_kind(run) == "simulation"


@pytest.fixture(scope="module")
def vehicle_sweep(tmp_path_factory):
    plant = VehiclePlant.from_preset("half-car")
    spec = ds.SweepSpec(
        parse_axis("gain:1000:3000:2", control=True),
        parse_axis("tau:0.005:0.015:2", control=True),
        plant,
        Skyhook(2000.0, semiactive=False),
        SpeedBump(),
        0.5,
    )
    out = tmp_path_factory.mktemp("vsweep") / "half.csv"
    return ds.run_sweep(spec, out, workers=1), out


def test_vehicle_sweep_as_dataframe_and_dataset(vehicle_sweep):
    result, path = vehicle_sweep
    spec = result.spec
    assert "rms_front_suspension_travel" in spec.index_columns
    df = ds.to_dataframe(result)
    assert list(df.columns) == list(spec.index_columns)
    assert df.attrs["units"]["rms_rear_tire_load"] == "N"
    rows = pd.read_csv(path).set_index(["gain", "tau"]).sort_index()
    for c in ("rms_front_suspension_travel", "aw_pitch_acceleration", "point_vtv"):
        assert_array_equal(df[c].to_numpy(), rows[c].to_numpy())
    labelled = ds.to_xarray(result)
    from_file = ds.to_xarray(path)  # the CSV with its sidecar
    for c in spec.index_columns:
        assert_array_equal(labelled[c].values, result.values[c])
        assert_array_equal(from_file[c].values, result.values[c])
    assert from_file["rms_rear_tire_load"].attrs["units"] == "N"
    # one point against a ride of its own
    plant, law, delays = spec.case(3)
    want = ride_indices(plant.ride(law, delays, SpeedBump(), 0.5))
    gain, tau = spec.point(3)
    got = labelled["rms_front_suspension_travel"].sel(gain=gain, tau=tau).item()
    assert got == pytest.approx(want["rms_front_suspension_travel"], rel=1e-12)
    assert np.isfinite(got)
