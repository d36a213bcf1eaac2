"""Exact frequency response vs an independent Laplace-domain derivation from eq. (1)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from delaysusp.model import PAPER_TABLE2
from delaysusp.response import quarter_car_frequency_response


def laplace_eq1(car, tau, f):
    """Solve the Laplace transform of eq. (1) for Z1, Z2 per unit Q by Cramer's rule."""
    m1, m2 = car.unsprung_mass, car.sprung_mass
    k1, k2 = car.tire_stiffness, car.suspension_stiffness
    s = 2j * np.pi * f
    c = car.base_damping + car.adjustable_damping * np.exp(-s * tau)
    # [[m1 s^2 + c s + k1 + k2, -(c s + k2)], [-(c s + k2), m2 s^2 + c s + k2]] [Z1, Z2] = [k1, 0] Q
    a11, a12 = m1 * s**2 + c * s + k1 + k2, -(c * s + k2)
    a22 = m2 * s**2 + c * s + k2
    det = a11 * a22 - a12 * a12
    z1, z2 = k1 * a22 / det, -a12 * k1 / det
    return s**2 * z2, z2 - z1, k1 * (z1 - 1.0)


@settings(max_examples=30, deadline=None)
@given(cr=st.floats(0, 3000), tau=st.floats(0, 0.3), f=st.floats(0.05, 60))
def test_matches_laplace_solution_of_equation_1(cr, tau, f):
    car = PAPER_TABLE2.with_adjustable_damping(cr)
    fr = quarter_car_frequency_response(car, tau, [f])
    body, travel, tire = laplace_eq1(car, tau, f)
    assert fr.responses["body_acceleration"][0] == pytest.approx(body, rel=1e-9)
    assert fr.responses["suspension_travel"][0] == pytest.approx(travel, rel=1e-9)
    assert fr.responses["tire_load"][0] == pytest.approx(tire, rel=1e-9)


def test_unstable_case_is_flagged():
    car = PAPER_TABLE2.with_adjustable_damping(1300.0)
    assert quarter_car_frequency_response(car, 0.024, [1.0]).stable
    unstable = quarter_car_frequency_response(car, 0.026, [1.0])
    assert not unstable.stable and "warning" in unstable.to_dict()


def test_static_limits():
    fr = quarter_car_frequency_response(PAPER_TABLE2, 0.1, [0.0])
    for name in ("body_acceleration", "suspension_travel", "tire_load"):
        assert abs(fr.responses[name][0]) < 1e-9
