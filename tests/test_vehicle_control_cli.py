"""``control --model``: the JSON of a law per damper, and the byte budget of vehicle rides.

* A law per damper (``--law constant`` without ``--gain``: each damper keeps its
  own ``c_r``) puts each damper's fields only under ``per_damper``; the top level
  holds only what the flags set for the whole vehicle. Checked on a half car whose
  front and rear ``c_r`` differ, against the ``--param`` values given.
* The keys issue #13 names stay where they are.
* A vehicle ride is sized before it allocates (``VehiclePlant.ride_size``): the
  estimate bounds the peak that ``tracemalloc`` measures on real rides (and is
  within 2x of it), a ride over the byte budget is refused before it allocates,
  and ``control``, ``sweep`` and ``design --model full-car --duration 600`` (2 GB,
  accepted before) exit 2 with one line naming ``--duration`` and the limit.
"""

from __future__ import annotations

import contextlib
import io
import json
import time
import tracemalloc

import pytest

from delaysusp.cli import main
from delaysusp.cli.vehicle_laws import VEHICLE_LAW_FIELDS, law_dict
from delaysusp.model.control_laws import ConstantDamping, Skyhook
from delaysusp.model.roads import SpeedBump
from delaysusp.studies import vehicle_control
from delaysusp.studies.sweep import SweepSpec
from delaysusp.studies.vehicle_control import VehiclePlant

FRONT, REAR = 1200.0, 1800.0  # [N*s/m], distinct so the first damper's c_r cannot pass as both


def _run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    return status, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def half_car_json() -> dict:
    status, out, _ = _run(
        [
            "control", "--model", "half-car",
            "--param", f"front_adjustable_damping={FRONT:g}",
            "--param", f"rear_adjustable_damping={REAR:g}",
            "--law", "constant", "--duration", "1", "--json", "--quiet",
        ]
    )  # fmt: skip
    assert status == 0
    return json.loads(out)


def test_per_damper_fields_only_under_per_damper(half_car_json):
    law = half_car_json["laws"][0]["law"]
    each = law["per_damper"]
    assert {k: v["cr"] for k, v in each.items()} == {
        "front_adjustable_damper": FRONT,
        "rear_adjustable_damper": REAR,
    }
    assert set(law) - {"per_damper"} <= set(VEHICLE_LAW_FIELDS)
    assert "cr" not in law and "formula" not in law
    assert law["law"] == "constant"
    assert (law["c_min"], law["c_max"]) == (0.0, 3000.0)  # the --c-min, --c-max defaults


def test_issue_13_keys_stay_where_they_are(half_car_json):
    d = half_car_json
    for key in ("model", "delays_s", "road_lags_s", "road_tracks", "laws"):
        assert key in d, key
    row = d["laws"][0]
    for key in ("laws", "unstable_roots_at_delays", "stable_at_delays", "ray_margin"):
        assert key in row["stability"], key
    for damper in ("semiactive", "ideal"):
        for key in ("rms", "peak", "weighted_rms", "point_vtv", "comfort", "diverged"):
            assert key in row[damper], (damper, key)


def test_one_law_on_every_damper_is_its_own_dict():
    law = Skyhook(2500.0, semiactive=True)
    assert law_dict(law) == law.to_dict()


def test_a_field_the_dampers_do_not_share_is_not_at_the_top():
    """A mapping whose dampers differ in a whole-vehicle field keeps it per damper only."""
    d = law_dict({"a": ConstantDamping(cr=1.0, c_max=10.0), "b": ConstantDamping(cr=2.0)})
    assert "c_max" not in d and "cr" not in d
    assert d["per_damper"]["a"]["c_max"] == 10.0
    assert d["law"] == "constant"


def test_text_output_names_the_per_damper_gain():
    status, out, _ = _run(
        [
            "control", "--model", "half-car",
            "--param", f"front_adjustable_damping={FRONT:g}",
            "--param", f"rear_adjustable_damping={REAR:g}",
            "--law", "constant", "--no-simulate", "--quiet",
        ]
    )  # fmt: skip
    assert status == 0
    assert "per damper" in out


# --- the byte budget of a vehicle ride -----------------------------------------------------

SEMIACTIVE = Skyhook(2500.0, semiactive=True)  # four force laws on the full car
IDEAL = Skyhook(2500.0, semiactive=False)  # a linear closed loop


def _peak(fn) -> int:
    """Peak bytes ``fn()`` allocates (numpy's buffers are traced too)."""
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.mark.parametrize(
    ("preset", "law", "series"),
    [
        ("full-car", SEMIACTIVE, True),
        ("full-car", SEMIACTIVE, False),
        ("full-car", IDEAL, True),
        ("half-car", SEMIACTIVE, True),
    ],
    ids=["full-semiactive", "full-semiactive-indices", "full-ideal", "half-semiactive"],
)
def test_ride_size_bounds_the_measured_peak(monkeypatch, preset, law, series):
    """The compiled path, as every ride near the budget takes: the uncompiled one runs only
    work of a few seconds (integrate.PYTHON_BUDGET, COMPILE_BUDGET), tens of MB at most."""
    from delaysusp.simulation import integrate

    monkeypatch.setattr(integrate, "_python_spent", [float("inf")])  # no uncompiled run
    plant = VehiclePlant.from_preset(preset)
    road, delays, duration = SpeedBump(), plant.delays(0.01), 20.0
    plant.ride(law, delays, road, 1.0, output_series=series)  # compile and warm the caches
    dt = plant.step(law, delays, road, duration)
    size = plant.ride_size(duration, dt, output_series=series)
    peak = _peak(lambda: plant.ride(law, delays, road, duration, dt, output_series=series))
    assert size.steps > 20_000  # the series dominate the fixed costs
    assert peak <= size.bytes <= 2 * peak, (peak, size.bytes)


def test_a_ride_over_the_budget_is_refused_before_it_allocates(monkeypatch):
    """With the budget at 20 MB, a 30 s full-car ride (about 37 MB) is refused at once."""
    plant = VehiclePlant.from_preset("full-car")
    road, delays = SpeedBump(), plant.delays(0.01)
    plant.ride(SEMIACTIVE, delays, road, 1.0)
    monkeypatch.setattr(vehicle_control, "MAX_RUN_BYTES", 20_000_000)
    errors = []

    def ride():
        try:
            plant.ride(SEMIACTIVE, delays, road, 30.0)
        except ValueError as exc:
            errors.append(str(exc))

    peak = _peak(ride)
    assert errors and "at most 0.02 GB" in errors[0] and "shorter duration" in errors[0]
    assert peak < 1_000_000  # nothing of the ride's size was allocated
    size = plant.ride_size(30.0, plant.step(SEMIACTIVE, delays, road, 30.0))
    assert size.bytes > 20_000_000 >= (size.max_duration / size.dt + 1) * size.bytes_per_node


def test_max_duration_fits_the_budget():
    plant = VehiclePlant.from_preset("full-car")
    size = plant.ride_size(600.0, 3e-4)
    assert size.bytes > size.limit
    plant.ride_size(size.max_duration, 3e-4).check()  # the longest ride the message offers
    with pytest.raises(ValueError, match="shorter duration"):
        plant.ride_size(size.max_duration + 2 * size.dt, 3e-4).check()


@pytest.mark.parametrize("dt", [0.0, -1e-3, float("nan"), float("inf")])
def test_ride_size_refuses_a_bad_step(dt):
    with pytest.raises(ValueError, match="dt must be finite and > 0"):
        VehiclePlant.from_preset("half-car").ride_size(1.0, dt)


def test_an_absurd_ride_is_sized_without_overflow():
    size = VehiclePlant.from_preset("full-car").ride_size(1e300, 1e-300)
    with pytest.raises(ValueError, match="at most 1.5 GB"):
        size.check()


LONG = ["--model", "full-car", "--duration", "600", "--quiet"]


@pytest.mark.parametrize(
    "argv",
    [
        ["control", "--law", "skyhook", "--gain", "2500", "--json"],
        ["control", "--law", "skyhook", "--gain", "2500", "--damper", "semiactive"],
        ["sweep", "--law", "skyhook", "--x", "gain:1000:3000:2", "--y", "tau:0:0.02:2",
         "--out", "{tmp}/s.csv", "--workers", "1"],
        ["design", "--law", "skyhook", "--grid", "3", "--workers", "1"],
    ],
    ids=["control-json", "control-text", "sweep", "design"],
)  # fmt: skip
def test_cli_refuses_a_600_s_full_car_ride_in_one_line(tmp_path, argv):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    t0 = time.perf_counter()
    status, out, err = _run([*argv, *LONG])
    assert status == 2
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "--duration" in err and "at most 1.5 GB" in err
    assert time.perf_counter() - t0 < 10  # refused, not run (the run took 19 s and 2.1 GB)
    assert not (tmp_path / "s.csv").exists()  # the sweep refused before writing


def test_sweep_spec_refuses_at_construction():
    plant = VehiclePlant.from_preset("full-car")
    from delaysusp.model.axes import parse_axis

    with pytest.raises(ValueError, match="at most 1.5 GB"):
        SweepSpec(
            parse_axis("gain:1000:3000:2", control=True),
            parse_axis("tau:0:0.02:2", control=True),
            plant, SEMIACTIVE, SpeedBump(), 600.0,
        )  # fmt: skip


def test_description_of_a_law_per_damper_names_every_damper(half_car_json):
    """Not the first damper's text: each damper's own c_r appears in the description."""
    text = half_car_json["laws"][0]["description"]
    assert "front_adjustable_damper" in text and "rear_adjustable_damper" in text
    assert f"{FRONT:g}" in text and f"{REAR:g}" in text
