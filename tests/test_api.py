"""The notebook API of issue 10 item 5: constructors, unit-named keywords, guarded
arguments, short reprs and ``.plot()`` methods of the model, analysis and signals layers."""

from __future__ import annotations

import json

import pytest

from delaysusp.model.quarter_car import PAPER_TABLE2, QuarterCar

from ._golden import run_cli

# Table 2 of Wang, Luo & Zhang (2023), typed out again (not read from the package).
TABLE2 = dict(
    sprung_mass=350.0,
    unsprung_mass=40.0,
    suspension_stiffness=27_000.0,
    tire_stiffness=254_000.0,
    base_damping=1_000.0,
)


# --- one documented default for c_r ------------------------------------------------


def test_paper_constructor_is_table_2_with_the_given_cr():
    assert QuarterCar.paper(1300.0) == QuarterCar(**TABLE2, adjustable_damping=1300.0)
    assert QuarterCar.paper(adjustable_damping=0.0).adjustable_damping == 0.0


def test_paper_default_cr_is_800_like_the_preset():
    assert QuarterCar.paper() == PAPER_TABLE2
    assert PAPER_TABLE2.adjustable_damping == 800.0


def test_plain_constructor_default_cr_is_zero_and_documented():
    assert QuarterCar(**TABLE2).adjustable_damping == 0.0
    doc = QuarterCar.__doc__
    assert "Default 0" in doc and "800" in doc


def test_paper_constructor_validates_cr():
    with pytest.raises(ValueError, match="adjustable_damping"):
        QuarterCar.paper(-1.0)


def test_cli_model_defaults_are_the_paper_car():
    # the CLI with no model flag analyses QuarterCar.paper() (c_r = 800)
    out = json.loads(run_cli(["stability", "--tau-max", "0.1", "--json"]))
    assert out["model"] == QuarterCar.paper().to_dict()
