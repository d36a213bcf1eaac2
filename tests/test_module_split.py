"""The modules split by concern (issue 15 review) keep their public names where they were.

``analysis/limit_cycle.py``, ``model/dampers.py``, ``simulation/nonlinear.py`` and
``studies/identify.py`` gave their parts to new modules; every name they exported
before the split is still importable from them and is the object the new module
defines (a re-export, not a copy), and no module of the four families outgrows the
600 lines the split aimed at.
"""

import importlib
from pathlib import Path

import pytest

import delaysusp

#: The names each module offered before the split (its ``__all__`` then, plus the public
#: constants and the evaluators the tests import), and the module that now defines each.
BEFORE_SPLIT = {
    "delaysusp.analysis.limit_cycle": {
        "Mesh": "limit_cycle_mesh",
        "DEFAULT_INTERVALS": "limit_cycle_mesh",
        "DEFAULT_DEGREE": "limit_cycle_mesh",
        "PeriodicOrbit": "limit_cycle_orbit",
        "OrbitNotConverged": "limit_cycle_orbit",
        "solve_orbit": "limit_cycle_orbit",
        "floquet_multipliers": "limit_cycle_floquet",
        "HopfPoint": "limit_cycle_hopf",
        "hopf_points": "limit_cycle_hopf",
        "neutral_zero_root": "limit_cycle_hopf",
        "linear_growth_rate": "limit_cycle_hopf",
        "MAX_DELAY": "limit_cycle_hopf",
        "Branch": "limit_cycle_branch",
        "continue_branch": "limit_cycle_branch",
        "LimitCycleSweep": "limit_cycle",
        "limit_cycle_sweep": "limit_cycle",
        "sweep_work": "limit_cycle",
        "MAX_DELAYS": "limit_cycle",
        "MAX_WORK": "limit_cycle",
    },
    "delaysusp.model.dampers": {
        "Damper": "dampers_base",
        "SmallMotion": "dampers_base",
        "DelayOn": "dampers_base",
        "_NP": "dampers_base",
        "_PY": "dampers_base",
        "LinearDamper": "dampers_linear",
        "SaturatedDamper": "dampers_linear",
        "BinghamDamper": "dampers_mr",
        "BoucWenDamper": "dampers_mr",
        "TanhDamper": "dampers_mr",
        "DAMPER_OUTPUT_NAMES": "dampers_car",
        "nonlinear_quarter_car": "dampers_car",
        "DAMPER_MODELS": "dampers",
        "DEFAULT_FORCE_LIMIT": "dampers",
        "make_damper": "dampers",
    },
    "delaysusp.simulation.nonlinear": {
        "NonlinearSimulation": "nonlinear_result",
        "simulated_steady_state": "nonlinear_steady",
        "POINT_COST": "nonlinear_cost",
        "simulate_nonlinear": "nonlinear",
        "simulate_damper": "nonlinear",
        "nonlinear_step": "nonlinear",
        "History": "nonlinear",
        "DAMPER_RATE_STEP": "nonlinear",
    },
    "delaysusp.studies.identify": {
        "FITTABLE": "identify_result",
        "IdentificationResult": "identify_result",
        "POOR_FIT_R2": "identify_result",
        "identify": "identify",
        "default_bounds": "identify",
        "MAX_GRID_POINTS": "identify",
        "MAX_STEPS_PER_SIMULATION": "identify",
    },
}

CASES = [(old, name, new) for old, names in BEFORE_SPLIT.items() for name, new in names.items()]


@pytest.mark.parametrize(("old", "name", "new"), CASES, ids=[f"{c[0]}.{c[1]}" for c in CASES])
def test_name_still_importable_and_the_same_object(old, name, new):
    module = importlib.import_module(old)
    home = importlib.import_module(f"{old.rsplit('.', 1)[0]}.{new}")
    assert hasattr(module, name), f"{old} lost {name}"
    assert getattr(module, name) is getattr(home, name)
    defined_in = getattr(getattr(home, name), "__module__", None)
    if isinstance(getattr(home, name), type) or callable(getattr(home, name)):
        if defined_in and defined_in.startswith("delaysusp"):  # not typing aliases
            assert defined_in == home.__name__, f"{name} is defined in {defined_in}"


@pytest.mark.parametrize("old", sorted(BEFORE_SPLIT))
def test_all_lists_only_existing_names(old):
    module = importlib.import_module(old)
    missing = [n for n in module.__all__ if not hasattr(module, n)]
    assert not missing


FAMILIES = ["analysis/limit_cycle*.py", "model/dampers*.py", "simulation/nonlinear*.py",
            "studies/identify*.py"]  # fmt: skip


@pytest.mark.parametrize("pattern", FAMILIES)
def test_modules_of_the_split_stay_under_600_lines(pattern):
    root = Path(delaysusp.__file__).parent
    files = sorted(root.glob(pattern))
    assert len(files) >= 2, pattern  # the module and at least one part
    long = {f.name: n for f in files if (n := len(f.read_text().splitlines())) > 600}
    assert not long
