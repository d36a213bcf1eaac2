"""Simulate, then analyse in time and frequency: the study behind the paper's Figs. 5-7.

For each delay the quarter car is simulated over the road; each requested
signal is decimated (anti-alias FIR, :func:`scipy.signal.resample_poly`) to
an analysis rate that keeps the suspension's content (default 200 Hz:
Nyquist 100 Hz, far above the ~15 Hz wheel-hop crossing), then turned into a
spectrogram and band powers (:mod:`delaysusp.signals.timefreq`). The body
acceleration is also W_k weighted (ISO 2631-1, :mod:`delaysusp.signals.comfort`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from scipy.signal import resample_poly

from .._util.progress import ProgressCallback, track
from ..analysis.stability import quarter_car_stability
from ..model.outputs import OUTPUT_NAMES
from ..model.quarter_car import QuarterCar, quarter_car_dde
from ..model.roads import Road
from ..signals.comfort import weighted_rms
from ..signals.timefreq import (
    BandPower,
    Spectrogram,
    band_power,
    default_bands,
    spectrogram,
    wavelet_scalogram,
)
from ..simulation.integrate import default_step
from ..simulation.simulate import simulate

__all__ = [
    "TimeFrequencyItem",
    "TimeFrequencyResult",
    "time_frequency_study",
    "decimate_to",
]

#: Highest analysis rate [Hz]: the integration step is shortened to divide it.
MAX_SAMPLE_RATE = 20_000.0


@dataclass(frozen=True, eq=False)
class TimeFrequencyItem:
    """One signal at one delay: its spectrogram and band powers."""

    signal: str
    tau: float
    spectrogram: Spectrogram
    bands: BandPower
    diverged: bool
    diverged_at: float | None
    weighted_rms_body_acceleration: float
    #: Energy after anti-alias decimation over the energy of the simulated signal.
    energy_retained: float = 1.0

    def to_dict(self) -> dict:
        return {
            "signal": self.signal,
            "tau": self.tau,
            "energy_retained_by_decimation": self.energy_retained,
            "diverged": self.diverged,
            "diverged_at": self.diverged_at,
            "weighted_rms_body_acceleration": self.weighted_rms_body_acceleration,
            "spectrogram": self.spectrogram.to_dict(),
            **self.bands.to_dict(),
        }


@dataclass(frozen=True, eq=False)
class TimeFrequencyResult:
    """Every (signal, delay) analysed, plus the crossing frequencies [Hz] to mark."""

    car: QuarterCar
    method: str
    sample_rate: float
    crossings_hz: list[float]
    items: list[TimeFrequencyItem]

    def __repr__(self) -> str:
        return f"TimeFrequencyResult({len(self.items)} spectra)"

    def spectrogram_grid(self) -> dict[tuple[str, float], Spectrogram]:
        """``{(signal, tau): Spectrogram}`` for :func:`~delaysusp.plotting.timefreq.plot_spectrograms`."""
        return {(it.signal, it.tau): it.spectrogram for it in self.items}

    def band_power_by_tau(self, signal: str) -> dict[float, BandPower]:
        """``{tau: BandPower}`` of one signal."""
        return {it.tau: it.bands for it in self.items if it.signal == signal}

    def to_dict(self) -> dict:
        first = self.items[0]
        return {
            "model": self.car.to_dict(),
            "method": self.method,
            "sample_rate_hz": self.sample_rate,
            "crossing_frequencies_hz": list(self.crossings_hz),
            "signal": first.signal,
            "tau": first.tau,
            # the first (signal, delay); every pair is in "results"
            "bands": first.bands.to_dict()["bands"],
            "results": [it.to_dict() for it in self.items],
        }


def decimate_to(x: np.ndarray, fs: float, target: float) -> tuple[np.ndarray, float]:
    """Resample ``x`` from ``fs`` to about ``target`` [Hz] with an anti-alias FIR.

    Returns the resampled signal and its exact rate ``fs * up / down``.
    """
    if target >= fs:
        return np.asarray(x, dtype=float), fs
    q = fs / target
    if abs(q - round(q)) < 1e-9 * q:  # integer factor: the rate is exactly the target
        return resample_poly(np.asarray(x, dtype=float), 1, round(q)), target
    ratio = Fraction(target / fs).limit_denominator(2000)
    up, down = ratio.numerator, ratio.denominator
    return resample_poly(np.asarray(x, dtype=float), up, down), fs * up / down


def time_frequency_study(
    car: QuarterCar,
    taus: Sequence[float],
    road: Road,
    duration: float,
    *,
    signals: Sequence[str] = ("body_acceleration",),
    dt: float | None = None,
    bands: list[tuple[float, float]] | None = None,
    method: str = "stft",
    sample_rate: float = 200.0,
    segment_length: int | None = None,
    hop: int | None = None,
    window: str = "hann",
    state_bound: float | None = None,
    progress: ProgressCallback | None = None,
) -> TimeFrequencyResult:
    """Simulate each delay and analyse each signal.

    Parameters
    ----------
    car : QuarterCar
    taus : sequence of float
        Delays [s].
    road : Road
    duration : float
        Simulated time [s].
    signals : sequence of str
        Any of :data:`OUTPUT_NAMES`.
    bands : list of (float, float), optional
        Bands [Hz]; default 20 Hz bands up to the analysis Nyquist frequency.
    method : {"stft", "cwt"}
    sample_rate : float
        Analysis rate [Hz] after decimation.
    segment_length, hop, window
        STFT options (see :func:`delaysusp.signals.timefreq.spectrogram`).
    """
    unknown = [s for s in signals if s not in OUTPUT_NAMES]
    if unknown:
        raise ValueError(f"unknown signal {unknown[0]!r}; allowed: {', '.join(OUTPUT_NAMES)}")
    if method not in ("stft", "cwt"):
        raise ValueError(f"unknown method {method!r}; allowed: stft, cwt")
    kwargs = {} if state_bound is None else {"state_bound": state_bound}
    analysis = quarter_car_stability(car, max(max(taus), 1e-6))
    crossings_hz = sorted(c.frequency_hz for c in analysis.crossings)
    dde = quarter_car_dde(car)
    # fastest mode of the car (tau = 0 roots, and the crossings): the analysis must keep it
    fastest = max(
        [*crossings_hz, float(np.max(np.abs(np.linalg.eigvals(dde.A + dde.B).imag))) / (2 * np.pi)]
    )
    if not (math.isfinite(sample_rate) and 4 * fastest <= sample_rate <= MAX_SAMPLE_RATE):
        raise ValueError(
            f"sample rate {sample_rate:g} Hz: allowed {4 * fastest:.3g}-{MAX_SAMPLE_RATE:g} Hz "
            f"(Nyquist at least twice the fastest mode, {fastest:.3g} Hz)"
        )
    items: list[TimeFrequencyItem] = []
    rate = sample_rate
    for tau in track(list(taus), progress):
        step = dt
        if step is None:
            # the default step, shortened so that the analysis rate divides the sampling rate
            step = default_step(dde, tau, road.max_frequency, duration)
            step = 1.0 / (sample_rate * math.ceil(1.0 / (step * sample_rate)))
        sim = simulate(car, tau, road, duration, step, **kwargs)
        fs = 1.0 / sim.dt
        aw = weighted_rms(sim.signals["body_acceleration"], sim.dt)
        for name in signals:
            raw = sim.signals[name]
            x, rate = decimate_to(raw, fs, sample_rate)
            raw_energy = float(np.sum(raw**2) / fs)
            kept = float(np.sum(x**2) / rate) / raw_energy if raw_energy > 0 else 1.0
            if method == "stft":
                spec = spectrogram(x, rate, segment_length=segment_length, hop=hop, window=window)
            else:
                spec = wavelet_scalogram(x, rate)
            chosen = bands if bands is not None else default_bands(rate / 2)
            if max(hi for _, hi in chosen) > rate / 2 * (1 + 1e-9):
                raise ValueError(
                    f"band up to {max(hi for _, hi in chosen):g} Hz exceeds the Nyquist "
                    f"frequency {rate / 2:g} Hz of the analysis rate; raise sample_rate"
                )
            items.append(
                TimeFrequencyItem(
                    signal=name,
                    tau=float(tau),
                    spectrogram=spec,
                    bands=band_power(spec, chosen),
                    diverged=sim.diverged,
                    diverged_at=sim.diverged_at,
                    weighted_rms_body_acceleration=aw,
                    energy_retained=kept,
                )
            )
    return TimeFrequencyResult(car, method, rate, crossings_hz, items)
