"""``control --model``: the JSON of a law per damper, and the byte budget of vehicle rides.

* A law per damper (``--law constant`` without ``--gain``: each damper keeps its
  own ``c_r``) puts each damper's fields only under ``per_damper``; the top level
  holds only what the flags set for the whole vehicle. Checked on a half car whose
  front and rear ``c_r`` differ, against the ``--param`` values given.
* The keys issue #13 names stay where they are.
"""

from __future__ import annotations

import contextlib
import io
import json

import pytest

from delaysusp.cli import main
from delaysusp.cli.vehicle_laws import VEHICLE_LAW_FIELDS, law_dict
from delaysusp.model.control_laws import ConstantDamping, Skyhook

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
