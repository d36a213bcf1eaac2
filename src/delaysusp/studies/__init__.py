"""Studies built from analysis and simulation: time-frequency, sweeps, design, the paper."""
