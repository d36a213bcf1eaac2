"""The parameter table (model/parameters.py): one source for names, units, aliases, ranges."""

from __future__ import annotations

from dataclasses import fields

import pytest

from delaysusp.model.parameters import (
    CAR_PARAMETERS,
    DELAY,
    LAW_PARAMETERS,
    canonical_parameter,
    parameter,
)
from delaysusp.model.quarter_car import PAPER_TABLE2, QuarterCar


def test_table_is_the_quarter_cars_fields_in_order():
    assert [p.name for p in CAR_PARAMETERS] == [f.name for f in fields(QuarterCar)]


def test_paper_symbols_and_units():
    # eq. (1) and Table 2 of Wang, Luo & Zhang (2023)
    assert {p.name: (p.symbol, p.unit) for p in CAR_PARAMETERS} == {
        "sprung_mass": ("m2", "kg"),
        "unsprung_mass": ("m1", "kg"),
        "suspension_stiffness": ("k2", "N/m"),
        "tire_stiffness": ("k1", "N/m"),
        "base_damping": ("c2", "N*s/m"),
        "adjustable_damping": ("c_r", "N*s/m"),
    }
    assert (DELAY.name, DELAY.unit, DELAY.aliases) == ("tau", "s", ("delay",))


@pytest.mark.parametrize("p", CAR_PARAMETERS, ids=lambda p: p.name)
def test_ranges_agree_with_the_quarter_car(p):
    """The table's bound is the one QuarterCar enforces (it keeps its own check for now)."""
    edge = {p.name: 0.0}
    if p.positive:
        with pytest.raises(ValueError, match="> 0"):
            QuarterCar(**{**PAPER_TABLE2.to_dict(), **edge})
    else:
        QuarterCar(**{**PAPER_TABLE2.to_dict(), **edge})
    assert not p.admits(-1.0) and p.admits(1.0) and p.admits(0.0) is not p.positive


@pytest.mark.parametrize(
    ("name", "canonical"),
    [("CR", "adjustable_damping"), (" c-r ", "adjustable_damping"), ("Delay", "tau")],
)
def test_case_blanks_and_dashes_do_not_matter(name, canonical):
    assert canonical_parameter(name) == canonical


def test_law_parameters_only_with_control():
    with pytest.raises(ValueError, match="unknown parameter 'csky'"):
        canonical_parameter("csky")
    assert canonical_parameter("csky", control=True) == "sky_gain"
    assert {p.name for p in LAW_PARAMETERS} >= {"gain", "alpha", "c_min", "c_max"}
    assert parameter("cmax").unit == "N*s/m" and parameter("alpha").unit == "1"


def test_unknown_name_lists_the_known_ones():
    with pytest.raises(ValueError, match="known: adjustable_damping, base_damping, .*delay"):
        canonical_parameter("wheel")
