"""The vehicle side of a sweep (studies/vehicle_sweep.py), apart from the grid and its executors.

* An axis of one named delay sets that delay only, ``tau`` sets them all, a preset
  parameter rebuilds the plant (its value read back from the model), a law parameter
  is set on every damper's law.
* The sweep's byte check at the corners takes the given ``dt``; a spec over the budget
  is refused at construction, before any ride.
* ``studies/sweep.py`` holds no vehicle code (one concept) and stays under 600 lines.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from delaysusp.model.axes import parse_axis
from delaysusp.model.control_laws import ConstantDamping, Skyhook
from delaysusp.model.roads import SpeedBump
from delaysusp.studies import sweep, vehicle_sweep
from delaysusp.studies.sweep import SweepSpec
from delaysusp.studies.vehicle_control import VehiclePlant


@pytest.fixture(scope="module")
def plant():
    return VehiclePlant.from_preset("half-car", delays="per-axle")


def test_delay_axes(plant):
    delays = plant.delays(0.01)
    axis = parse_axis("tau_rear:0:0.05:3", control=True, delays=("tau_front", "tau_rear"))
    _, _, got = vehicle_sweep.apply_vehicle_axis(axis, 0.04, plant, None, delays)
    assert got == {"tau_front": 0.01, "tau_rear": 0.04}
    _, _, every = vehicle_sweep.apply_vehicle_axis(
        parse_axis("tau:0:0.05:3", control=True), 0.03, plant, None, delays
    )
    assert every == {"tau_front": 0.03, "tau_rear": 0.03}


def test_a_preset_parameter_rebuilds_the_plant(plant):
    from delaysusp.model.vehicle import PRESETS

    own = {p.name: p for p in PRESETS["half-car"].parameters}
    axis = parse_axis("sprung_mass:500:900:3", control=True, parameters=own)
    changed, _, _ = vehicle_sweep.apply_vehicle_axis(axis, 777.0, plant, None, plant.delays(0.0))
    assert changed.model.parameters["sprung_mass"] == 777.0
    assert plant.model.parameters["sprung_mass"] != 777.0


def test_a_law_parameter_on_every_damper(plant):
    per_damper = {r.name: Skyhook(1000.0) for r in plant.model.delayed_damper_rows}
    axis = parse_axis("gain:1000:3000:3", control=True)
    _, law, _ = vehicle_sweep.apply_vehicle_axis(axis, 2500.0, plant, per_damper, {})
    assert {lw.sky_gain for lw in law.values()} == {2500.0}
    _, own, _ = vehicle_sweep.apply_vehicle_axis(axis, 1800.0, plant, None, {})
    assert own == ConstantDamping(cr=1800.0)  # the model's own dampers: one c_r on each
    assert vehicle_sweep.vehicle_law_dict(None) is None
    assert set(vehicle_sweep.vehicle_law_dict(per_damper)) == set(per_damper)


def test_the_corner_check_takes_the_given_step():
    full = VehiclePlant.from_preset("full-car")
    x = parse_axis("gain:1000:3000:2", control=True)
    y = parse_axis("tau:0:0.02:2", control=True)
    law, road = Skyhook(2500.0, semiactive=True), SpeedBump()
    SweepSpec(x, y, full, law, road, 10.0)  # 10 s at the default step: about 12 MB
    with pytest.raises(ValueError, match="at most 1.5 GB"):
        SweepSpec(x, y, full, law, road, 10.0, dt=5e-6)  # 2e6 steps: about 2 GB


def test_sweep_py_holds_no_vehicle_code():
    path = Path(sweep.__file__)
    tree = ast.parse(path.read_text())
    defined = {n.name for n in tree.body if isinstance(n, ast.FunctionDef | ast.ClassDef)}
    assert not defined & {"_apply_vehicle", "_law_with", "_law_dict", "_each"}
    assert not defined & set(vehicle_sweep.__all__)
    assert path.read_text().count("\n") < 600
