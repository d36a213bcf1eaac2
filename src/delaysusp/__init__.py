"""delaysusp: stability and ride analysis of suspensions with a delayed semi-active damper.

Reference model: Wang C., Luo X., Zhang Y., "Time-Frequency Stability Analysis
of Semi-Active Suspension System", Automotive Engineer 2023(8): 21-29.
"""

import importlib

__version__ = "0.1.0"

# Public names -> defining module; imported on first use (PEP 562) so that
# `import delaysusp` and the CLI start fast.
_EXPORTS = {
    "PAPER_TABLE2": "model",
    "LinearDDE": "model",
    "QuarterCar": "model",
    "quarter_car_dde": "model",
    "QuasiPolynomial": "quasipoly",
    "quarter_car_quasi_polynomial": "quasipoly",
    "quasi_polynomial_from_dde": "quasipoly",
    "RouthTable": "routh",
    "routh_table": "routh",
    "Crossing": "stability",
    "GainInterval": "stability",
    "StabilityAnalysis": "stability",
    "analyze_delay_stability": "stability",
    "delay_independent_gain_intervals": "stability",
    "quarter_car_stability": "stability",
    "characteristic_roots": "roots",
    "stability_chart": "chart",
    "simulate": "simulate",
    "simulate_batch": "simulate",
    "SpeedBump": "roads",
    "ISO8608Road": "roads",
    "frequency_response": "response",
    "quarter_car_frequency_response": "response",
    "spectrogram": "timefreq",
    "band_power": "timefreq",
    "weighted_rms": "comfort",
}

__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'delaysusp' has no attribute {name!r}")
