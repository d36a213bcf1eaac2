"""delaysusp: stability and ride analysis of suspensions with a delayed semi-active damper.

Reference model: Wang C., Luo X., Zhang Y., "Time-Frequency Stability Analysis
of Semi-Active Suspension System", Automotive Engineer 2023(8): 21-29.
"""

import importlib

__version__ = "0.1.0"

# Public names -> defining module; imported on first use (PEP 562) so that
# `import delaysusp` and the CLI start fast.
_EXPORTS = {
    "PAPER_TABLE2": "model.quarter_car",
    "LinearDDE": "model.dde",
    "QuarterCar": "model.quarter_car",
    "quarter_car_dde": "model.quarter_car",
    "QuasiPolynomial": "analysis.quasipoly",
    "quarter_car_quasi_polynomial": "analysis.quasipoly",
    "quasi_polynomial_from_dde": "analysis.quasipoly",
    "RouthTable": "analysis.routh",
    "routh_table": "analysis.routh",
    "Crossing": "analysis.stability",
    "GainInterval": "analysis.stability",
    "StabilityAnalysis": "analysis.stability",
    "analyze_delay_stability": "analysis.stability",
    "delay_independent_gain_intervals": "analysis.stability",
    "quarter_car_stability": "analysis.stability",
    "characteristic_roots": "analysis.roots",
    "stability_chart": "analysis.chart",
    "simulate": "simulation.simulate",
    "simulate_batch": "simulation.batch",
    "SpeedBump": "model.roads",
    "ISO8608Road": "model.roads",
    "frequency_response": "analysis.response",
    "quarter_car_frequency_response": "analysis.response",
    "spectrogram": "signals.timefreq",
    "band_power": "signals.timefreq",
    "weighted_rms": "signals.comfort",
}

__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'delaysusp' has no attribute {name!r}")
