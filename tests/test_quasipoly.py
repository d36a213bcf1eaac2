import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from delaysusp.analysis.quasipoly import (
    QuasiPolynomial,
    quarter_car_coefficients,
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


def test_batched_closed_form_rows_are_the_scalar_closed_form():
    """quarter_car_coefficients on arrays (the charts' path) gives each car's eq. (16)-(17)."""
    rng = np.random.default_rng(3)
    cars = [
        QuarterCar(
            sprung_mass=rng.uniform(200, 600),
            unsprung_mass=rng.uniform(25, 70),
            suspension_stiffness=rng.uniform(1e4, 6e4),
            tire_stiffness=rng.uniform(1.5e5, 3.5e5),
            base_damping=rng.uniform(300, 2500),
            adjustable_damping=float(cr),
        )
        for cr in (0.0, 800.0, 1300.0, 4000.0)
    ]
    columns = {name: np.array([getattr(c, name) for c in cars]) for name in cars[0].to_dict()}
    P, Q = quarter_car_coefficients(**columns)
    assert P.shape == Q.shape == (len(cars), 5)
    for car, p, q in zip(cars, P, Q, strict=True):
        m1, m2 = car.unsprung_mass, car.sprung_mass
        k1, k2 = car.tire_stiffness, car.suspension_stiffness
        c2, cr = car.base_damping, car.adjustable_damping
        # eq. (16)-(17) written out again, independently of the package
        assert_allclose(p, [k1 * k2, k1 * c2, m2 * k1 + m2 * k2 + m1 * k2, (m1 + m2) * c2, m1 * m2])
        assert_allclose(q, [0.0, k1 * cr, 0.0, (m1 + m2) * cr, 0.0])
        scalar = quarter_car_quasi_polynomial(car)
        assert np.array_equal(scalar.p, p)
        assert np.array_equal(scalar.q, q[: len(scalar.q)]) and not np.any(q[len(scalar.q) :])


def test_scalar_parameters_broadcast_against_an_array():
    P, Q = quarter_car_coefficients(**{**PAPER_TABLE2.to_dict(), "adjustable_damping": [0.0, 1.0]})
    assert P.shape == (2, 5) and np.array_equal(P[0], P[1])
    assert_allclose(
        Q[1],
        quarter_car_quasi_polynomial(PAPER_TABLE2.with_adjustable_damping(1.0)).q.tolist() + [0.0],
    )
    assert not np.any(Q[0])


def test_chart_coefficients_are_the_monic_closed_form():
    from delaysusp.analysis.chart import _coefficients

    cr = np.array([0.0, 800.0, 1300.0])
    params = {k: np.full(3, v) for k, v in PAPER_TABLE2.to_dict().items()}
    params["adjustable_damping"] = cr
    P, Q = _coefficients(params)
    for k, c in enumerate(cr):
        qp = quarter_car_quasi_polynomial(PAPER_TABLE2.with_adjustable_damping(c))
        lead = qp.p[-1]
        assert_allclose(P[k], qp.p / lead, rtol=1e-15)
        assert_allclose(Q[k, : len(qp.q)], qp.q / lead, rtol=1e-15)
        assert P[k, -1] == 1.0
