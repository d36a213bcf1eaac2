"""Hypothesis strategies shared by the tests."""

from hypothesis import strategies as st

from delaysusp.model.quarter_car import QuarterCar


def quarter_cars(
    *,
    sprung_mass=(200.0, 600.0),
    unsprung_mass=(25.0, 70.0),
    suspension_stiffness=(1.0e4, 6.0e4),
    tire_stiffness=(1.5e5, 3.5e5),
    base_damping=(300.0, 2500.0),
    adjustable_damping=(0.0, 4000.0),
):
    """Random passenger-car-like quarter cars; each argument is a (lo, hi) range [SI]."""
    return st.builds(
        QuarterCar,
        sprung_mass=st.floats(*sprung_mass),
        unsprung_mass=st.floats(*unsprung_mass),
        suspension_stiffness=st.floats(*suspension_stiffness),
        tire_stiffness=st.floats(*tire_stiffness),
        base_damping=st.floats(*base_damping),
        adjustable_damping=st.floats(*adjustable_damping),
    )
