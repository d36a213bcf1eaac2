"""Signal measures: performance indices, ISO 2631-1 comfort, time-frequency analysis.

Plain functions of sampled signals; no model, no simulation.
"""
