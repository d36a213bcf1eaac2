import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from delaysusp.model.dde import LinearDDE
from delaysusp.model.quarter_car import PAPER_TABLE2, QuarterCar, quarter_car_dde

GOOD = dict(
    sprung_mass=350.0,
    unsprung_mass=40.0,
    suspension_stiffness=27_000.0,
    tire_stiffness=254_000.0,
    base_damping=1_000.0,
    adjustable_damping=800.0,
)


def test_table2_preset_is_the_papers_table_2():
    # Table 2 of Wang, Luo & Zhang (2023); c_r = 800 N*s/m from section 4.
    assert PAPER_TABLE2 == QuarterCar(**GOOD)


@pytest.mark.parametrize(
    "name,value",
    [
        ("sprung_mass", 0.0),
        ("sprung_mass", -1.0),
        ("unsprung_mass", math.nan),
        ("suspension_stiffness", math.inf),
        ("tire_stiffness", 0.0),
        ("base_damping", -0.1),
        ("adjustable_damping", math.nan),
        ("adjustable_damping", "800"),
        ("sprung_mass", True),
    ],
)
def test_invalid_parameters_raise_clear_value_error(name, value):
    with pytest.raises(ValueError, match=name):
        QuarterCar(**{**GOOD, name: value})


def test_zero_damping_is_allowed():
    car = QuarterCar(**{**GOOD, "base_damping": 0.0, "adjustable_damping": 0.0})
    assert car.base_damping == 0.0


positive = st.floats(1e-2, 1e6, allow_nan=False)


@settings(max_examples=50, deadline=None)
@given(
    m2=positive,
    m1=positive,
    k2=positive,
    k1=positive,
    c2=st.floats(0, 1e4),
    cr=st.floats(0, 1e4),
    x=st.lists(st.floats(-1, 1), min_size=4, max_size=4),
    xd=st.lists(st.floats(-1, 1), min_size=4, max_size=4),
    q=st.floats(-0.1, 0.1),
)
def test_dde_form_reproduces_equation_1(m2, m1, k2, k1, c2, cr, x, xd, q):
    """x' = A x + B x(t - tau) + E q equals eq. (1) solved for the accelerations."""
    car = QuarterCar(m2, m1, k2, k1, c2, cr)
    dde = quarter_car_dde(car)
    z1, z2, v1, v2 = x
    force = cr * (xd[3] - xd[2])  # F(t - tau), eq. (1) third line
    body = -(k2 * (z2 - z1) + c2 * (v2 - v1) + force) / m2
    wheel = (k2 * (z2 - z1) + c2 * (v2 - v1) - k1 * (z1 - q) + force) / m1
    xdot = dde.A @ x + dde.B @ xd + dde.E[:, 0] * q
    np.testing.assert_allclose(xdot, [v1, v2, wheel, body], rtol=1e-12, atol=1e-9)
    y = dde.C @ x + dde.C_delayed @ xd + dde.D[:, 0] * q
    np.testing.assert_allclose(y, [body, z2 - z1, k1 * (z1 - q)], rtol=1e-12, atol=1e-9)


def test_linear_dde_validates_shapes():
    with pytest.raises(ValueError, match="square"):
        LinearDDE(A=np.zeros((2, 3)), B=np.zeros((2, 2)), E=np.zeros((2, 1)))
    with pytest.raises(ValueError, match="B must have shape"):
        LinearDDE(A=np.zeros((2, 2)), B=np.zeros((3, 3)), E=np.zeros((2, 1)))
    with pytest.raises(ValueError, match="finite"):
        LinearDDE(A=np.full((2, 2), np.nan), B=np.zeros((2, 2)), E=np.zeros((2, 1)))


def test_quarter_car_delayed_matrix_has_rank_one():
    assert quarter_car_dde(PAPER_TABLE2).delayed_rank() == 1
    assert quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(0.0)).delayed_rank() == 0
