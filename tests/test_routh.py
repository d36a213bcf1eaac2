import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from delaysusp.analysis.quasipoly import quarter_car_quasi_polynomial
from delaysusp.analysis.routh import routh_table
from delaysusp.model.quarter_car import PAPER_TABLE2


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-5, 5), min_size=1, max_size=7))
def test_routh_count_matches_eigenvalues(roots_re):
    """Polynomials built from known roots: RHP count from the table equals the truth."""
    rng = np.random.default_rng(len(roots_re))
    roots = []
    for r in roots_re:
        if abs(r) < 1e-2:
            r = 0.5
        if rng.random() < 0.5:
            w = rng.uniform(0.1, 3)
            roots += [complex(r, w), complex(r, -w)]
        else:
            roots.append(complex(r, 0))
    coeffs = np.real(np.poly(roots))[::-1]
    table = routh_table(coeffs)
    truth = sum(1 for z in roots if z.real > 0)
    assert table.unstable_roots == truth
    assert table.stable == (truth == 0)


def test_quarter_car_table_1_first_column():
    """Table 1 / eq. (6), corrected: the s^4 row holds m2 k1 + m2 k2 + m1 k2 (the paper prints m1 k1),
    and c0 = k1 C (a0 - (m1 + m2) k2) / a0 (the paper's eq. 6 mixes up the rows)."""
    car = PAPER_TABLE2.with_adjustable_damping(1300.0)
    m1, m2, k1, k2 = (
        car.unsprung_mass,
        car.sprung_mass,
        car.tire_stiffness,
        car.suspension_stiffness,
    )
    C = car.base_damping + car.adjustable_damping
    K = m2 * k1 + m2 * k2 + m1 * k2
    table = routh_table(quarter_car_quasi_polynomial(car).at_zero_delay())
    a0 = (K * (m1 + m2) * C - m1 * m2 * k1 * C) / ((m1 + m2) * C)
    c0 = (a0 * k1 * C - (m1 + m2) * C * k1 * k2) / a0
    expected = [m1 * m2, (m1 + m2) * C, a0, c0, k1 * k2]
    np.testing.assert_allclose(table.first_column, expected, rtol=1e-12)
    assert table.rows[0] == pytest.approx([m1 * m2, K, k1 * k2])
    # c0 > 0 reduces to m2^2 k1 / (m1 + m2) > 0: stable at tau = 0 for every c2 + c_r > 0.
    assert table.stable


def test_irregular_table_falls_back_to_roots():
    # s^3 + s^2 + s + 1 = (s + 1)(s^2 + 1): zero row, two roots on the axis
    table = routh_table([1.0, 1.0, 1.0, 1.0])
    assert not table.regular and not table.stable
    assert table.imaginary_axis_roots == 2 and table.unstable_roots == 0
