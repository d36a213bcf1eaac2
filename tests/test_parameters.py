"""The parameter table (model/parameters.py): one source for names, units, aliases, ranges."""

from __future__ import annotations

import math
import re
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
    """The table's range is the one QuarterCar enforces, both ends included."""
    base = PAPER_TABLE2.to_dict()
    for inside in (p.minimum, p.maximum, math.sqrt(max(p.minimum, 1e-3) * p.maximum)):
        if inside == 0.0 and p.positive:
            continue
        assert p.admits(inside)
        QuarterCar(**{**base, p.name: inside})
    for outside in (p.minimum * (1 - 1e-9) - 1e-300, p.maximum * (1 + 1e-9)):
        assert not p.admits(outside)
        with pytest.raises(ValueError, match=rf"{p.name} must be in \[.*\] {re.escape(p.unit)}"):
            QuarterCar(**{**base, p.name: outside})
    assert not p.admits(-1.0) and p.admits(0.0) is not p.positive


@pytest.mark.parametrize(
    ("name", "value", "message"),
    [
        ("sprung_mass", 1e308, "sprung_mass must be in [0.001, 1e+07] kg, got 1e+308"),
        ("unsprung_mass", 1e-300, "unsprung_mass must be in [0.001, 1e+07] kg, got 1e-300"),
        ("adjustable_damping", 1e300, "adjustable_damping must be in [0, 1e+07] N*s/m, got 1e+300"),
        ("tire_stiffness", 0.0, "tire_stiffness must be in [0.01, 1e+10] N/m, got 0"),
    ],
)
def test_extreme_values_are_refused_with_the_range(name, value, message):
    """Issue 11: finite but extreme values overflowed inside the analysis (tracebacks)."""
    with pytest.raises(ValueError) as info:
        QuarterCar(**{**PAPER_TABLE2.to_dict(), name: value})
    assert str(info.value) == message


def test_every_law_parameter_has_a_finite_range():
    for p in LAW_PARAMETERS:
        assert p.minimum == 0.0 and math.isfinite(p.maximum)
    assert (
        parameter("alpha").maximum == 1.0 and parameter("gain").range_text == "in [0, 1e+07] N*s/m"
    )


def test_docstring_ranges_are_the_tables():
    doc = " ".join(QuarterCar.__doc__.split())
    for p in CAR_PARAMETERS:
        assert f"``{p.symbol}`` [{p.unit}], {p.bound}" in doc, p.name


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
