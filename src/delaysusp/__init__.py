"""delaysusp: stability and ride analysis of suspensions with a delayed semi-active damper.

Reference model: Wang C., Luo X., Zhang Y., "Time-Frequency Stability Analysis
of Semi-Active Suspension System", Automotive Engineer 2023(8): 21-29.
"""

from .model import PAPER_TABLE2, LinearDDE, QuarterCar, quarter_car_dde
from .quasipoly import QuasiPolynomial, quarter_car_quasi_polynomial, quasi_polynomial_from_dde
from .routh import RouthTable, routh_table
from .stability import (
    Crossing,
    GainInterval,
    StabilityAnalysis,
    analyze_delay_stability,
    delay_independent_gain_intervals,
    quarter_car_stability,
)

__version__ = "0.1.0"

__all__ = [
    "PAPER_TABLE2",
    "LinearDDE",
    "QuarterCar",
    "quarter_car_dde",
    "QuasiPolynomial",
    "quarter_car_quasi_polynomial",
    "quasi_polynomial_from_dde",
    "RouthTable",
    "routh_table",
    "Crossing",
    "GainInterval",
    "StabilityAnalysis",
    "analyze_delay_stability",
    "delay_independent_gain_intervals",
    "quarter_car_stability",
]
