"""Axis syntax NAME:START:STOP:COUNT."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from delaysusp.model.axes import canonical_parameter, parse_axis


def test_inclusive_count_points():
    ax = parse_axis("cr:500:3000:251")
    assert ax.parameter == "adjustable_damping" and ax.name == "cr"
    v = ax.values
    assert v.size == 251 and v[0] == 500 and v[-1] == 3000
    assert np.allclose(np.diff(v), 10.0)
    assert ax.label == "cr [N*s/m]"


@pytest.mark.parametrize(
    ("name", "canonical"),
    [
        ("tau", "tau"),
        ("cr", "adjustable_damping"),
        ("c_r", "adjustable_damping"),
        ("m2", "sprung_mass"),
        ("sprung_mass", "sprung_mass"),
        ("sprung-mass", "sprung_mass"),
        ("k2", "suspension_stiffness"),
        ("suspension_stiffness", "suspension_stiffness"),
        ("k1", "tire_stiffness"),
        ("m1", "unsprung_mass"),
        ("c2", "base_damping"),
        ("adjustable_damping", "adjustable_damping"),
    ],
)
def test_names_and_aliases(name, canonical):
    assert canonical_parameter(name) == canonical
    assert parse_axis(f"{name}:1:2:3").parameter == canonical


@pytest.mark.parametrize(
    ("spec", "match"),
    [
        ("cr:500:3000", "NAME:START:STOP:COUNT"),
        ("cr:500:3000:10:1", "NAME:START:STOP:COUNT"),
        ("speed:0:1:3", "unknown parameter"),
        (":0:1:3", "empty"),
        ("cr:a:1:3", "START"),
        ("cr:0:inf:3", "not finite"),
        ("cr:0:1:-5", "COUNT must be >= 1"),
        ("cr:0:1:0", "COUNT must be >= 1"),
        ("cr:0:1:2.5", "not an integer"),
        ("cr:1:1:3", "START == STOP"),
        ("cr:0:1:1", "COUNT = 1"),
        ("tau:-0.1:0.3:3", ">= 0"),
        ("k2:0:1000:3", r"suspension_stiffness must be in \[0.01, 1e\+10\] N/m, got 0"),
        ("cr:0:1e300:3", r"adjustable_damping must be in \[0, 1e\+07\] N\*s/m, got 1e\+300"),
        ("cr:0:1:1000000", "<="),
    ],
)
def test_bad_specs(spec, match):
    with pytest.raises(ValueError, match=match):
        parse_axis(spec)


@settings(max_examples=40, deadline=None)
@given(
    start=st.floats(0.0, 1e4),
    width=st.floats(1e-3, 1e4),
    count=st.integers(2, 500),
)
def test_round_trip_and_endpoints(start, width, count):
    spec = f"tau:{start!r}:{start + width!r}:{count}"
    ax = parse_axis(spec)
    assert ax.values.size == count
    assert ax.values[0] == start and ax.values[-1] == start + width
    assert parse_axis(f"tau:{ax.start!r}:{ax.stop!r}:{ax.count}") == ax
