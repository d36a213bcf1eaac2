import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from delaysusp.analysis.quasipoly import (
    QuasiPolynomial,
    quarter_car_quasi_polynomial,
    quasi_polynomial_from_dde,
)
from delaysusp.model.dde import LinearDDE
from delaysusp.model.quarter_car import PAPER_TABLE2, QuarterCar, quarter_car_dde

from ._independent import quasi_polynomial_value

positive = st.floats(1.0, 1e6)


@settings(max_examples=60, deadline=None)
@given(
    m2=st.floats(50, 2000),
    m1=st.floats(5, 200),
    k2=st.floats(1e3, 2e5),
    k1=st.floats(5e4, 1e6),
    c2=st.floats(0, 5e3),
    cr=st.floats(0, 5e3),
    re=st.floats(-50, 50),
    im=st.floats(-200, 200),
    tau=st.floats(0, 1),
)
def test_derived_quasi_polynomial_equals_closed_form(m2, m1, k2, k1, c2, cr, re, im, tau):
    """P, Q derived from A, B equal eq. (16)-(17) (monic: divided by m1 m2) at random s."""
    car = QuarterCar(m2, m1, k2, k1, c2, cr)
    derived = quasi_polynomial_from_dde(quarter_car_dde(car))
    closed = quarter_car_quasi_polynomial(car).scaled(1.0 / (m1 * m2))
    s = complex(re, im)
    scale = abs(closed.P(s)) + abs(closed.Q(s) * np.exp(-s * tau)) + 1.0
    assert abs(derived(s, tau) - closed(s, tau)) <= 1e-10 * scale
    assert abs(derived.P(s) - closed.P(s)) <= 1e-10 * (abs(closed.P(s)) + 1.0)


@settings(max_examples=40, deadline=None)
@given(re=st.floats(-20, 100), im=st.floats(-300, 300), tau=st.floats(0, 1))
def test_quasi_polynomial_equals_determinant(re, im, tau):
    dde = quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(1300.0))
    qp = quasi_polynomial_from_dde(dde)
    s = complex(re, im)
    direct = quasi_polynomial_value(dde.A, dde.B, s, tau)
    scale = abs(qp.P(s)) + abs(qp.Q(s) * np.exp(-s * tau))
    # numpy's LU determinant of entries ~ exp(-s tau) loses digits to cancellation
    assert abs(qp(s, tau) - direct) <= 1e-8 * scale


def test_equation_4_expansion_of_the_corrected_determinant():
    """Eq. (3) misprints m2 as m1 in the second diagonal entry and drops c2 s; eq. (4) is right."""
    car = PAPER_TABLE2.with_adjustable_damping(1300.0)
    m1, m2, k1, k2 = (
        car.unsprung_mass,
        car.sprung_mass,
        car.tire_stiffness,
        car.suspension_stiffness,
    )
    c2, cr = car.base_damping, car.adjustable_damping
    s, tau = 0.3 + 7.0j, 0.02
    c = c2 + cr * np.exp(-s * tau)
    matrix = np.array(
        [[m1 * s**2 + c * s + k1 + k2, -c * s - k2], [-c * s - k2, m2 * s**2 + c * s + k2]]
    )
    eq4 = quarter_car_quasi_polynomial(car)(s, tau)
    assert abs(np.linalg.det(matrix) - eq4) <= 1e-12 * abs(eq4)


def test_rank_two_delay_is_rejected():
    dde = LinearDDE(A=-np.eye(2), B=np.eye(2), E=np.zeros((2, 1)))
    with pytest.raises(ValueError, match="rank 2"):
        quasi_polynomial_from_dde(dde)


def test_crossing_polynomial_is_f_of_equation_21():
    qp = quarter_car_quasi_polynomial(PAPER_TABLE2)
    for w in (1.0, 8.0, 50.0, 120.0):
        direct = abs(qp.P(1j * w)) ** 2 - abs(qp.Q(1j * w)) ** 2
        from numpy.polynomial import polynomial as npoly

        value = npoly.polyval(w**2, qp.crossing_polynomial())
        assert value == pytest.approx(direct, rel=1e-9, abs=1e-9 * abs(qp.P(1j * w)) ** 2)


def test_quasi_polynomial_rejects_zero_p():
    with pytest.raises(ValueError):
        QuasiPolynomial(np.zeros(3), np.ones(2))
