"""Time-frequency analysis of simulated signals: STFT spectrogram, CWT, band power.

The paper's Figs. 5-7 are spectrograms of body acceleration, suspension
travel and dynamic tire load near the critical delay; its conclusion rests on
the power per frequency band (0-20 Hz dominant).

The STFT uses :class:`scipy.signal.ShortTimeFFT` with a periodic Hann window
and 75 % overlap, for which the squared windows sum to a constant; the energy
density is scaled so that the sum over all slices and frequency bins equals
the signal's energy ``sum(x^2) dt`` exactly (Parseval). The continuous
wavelet transform uses PyWavelets' complex Morlet wavelet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

__all__ = [
    "Spectrogram",
    "BandPower",
    "spectrogram",
    "wavelet_scalogram",
    "band_power",
    "parse_bands",
    "check_bands",
    "default_bands",
    "MIN_SAMPLING_RATE",
]

Method = Literal["stft", "cwt"]

#: Smallest sampling rate [Hz] accepted: below 1 Hz the argument is almost surely a
#: time step [s] passed where the rate belongs (vehicle signals live at 0.5-100 Hz).
MIN_SAMPLING_RATE = 1.0


@dataclass(frozen=True, eq=False)
class Spectrogram:
    """Energy density over time and frequency.

    Attributes
    ----------
    times : numpy.ndarray
        Centre time of each slice [s].
    frequencies : numpy.ndarray
        Bin frequencies [Hz].
    energy : numpy.ndarray, shape (n_freq, n_time)
        Energy in each (bin, slice) cell [unit^2 s]; sums to the signal's energy.
    delta_t, delta_f : float
        Slice spacing [s] and bin spacing [Hz] (for CWT ``delta_f`` is the mean spacing).
    method : str
        ``"stft"`` or ``"cwt"``.
    signal_energy : float
        ``sum(x^2) dt`` of the analysed signal [unit^2 s].
    """

    times: np.ndarray
    frequencies: np.ndarray
    energy: np.ndarray
    delta_t: float
    delta_f: float
    method: str
    signal_energy: float
    window: str = ""
    segment_length: int = 0
    hop: int = 0
    #: Slices whose window lies wholly inside the record (``slice``); edge slices see
    #: the record's abrupt start or end as a broadband step, so figures skip them.
    interior: slice = field(default_factory=lambda: slice(None))

    def __repr__(self) -> str:
        f, t = self.frequencies, self.times
        method = self.method + (f" {self.window}" if self.window else "")
        return (
            f"Spectrogram({method}, {f.size} bins {f.min():g}..{f.max():g} Hz "
            f"(delta_f {self.delta_f:.4g} Hz), {t.size} slices {t.min():.4g}..{t.max():.4g} s "
            f"(delta_t {self.delta_t:.4g} s), signal energy {self.signal_energy:.4g})"
        )

    def plot(self, ax=None, **kwargs):
        """PSD [dB] over time and frequency; returns the matplotlib Figure.

        :func:`delaysusp.plotting.timefreq.plot_spectrogram` (imported here: the
        signals layer loads matplotlib only when a figure is wanted); ``ax`` an
        Axes to draw on, ``kwargs`` its options (``signal``, ``fmax``,
        ``dynamic_range_db``, ``crossings_hz``).
        """
        from ..plotting.timefreq import plot_spectrogram

        return plot_spectrogram(self, ax, **kwargs)[0]

    @property
    def psd(self) -> np.ndarray:
        """Power spectral density [unit^2/Hz] per cell: energy / (delta_t delta_f)."""
        return self.energy / (self.delta_t * self.delta_f)

    def psd_db(self, reference: float = 1.0) -> np.ndarray:
        """PSD in dB re ``reference`` [unit^2/Hz], floored at -300 dB (never -inf)."""
        return 10.0 * np.log10(np.maximum(self.psd / reference, 1e-30))

    def to_dict(self) -> dict:
        return {
            "method": self.method,
            "delta_t": self.delta_t,
            "delta_f": self.delta_f,
            "window": self.window,
            "segment_length": self.segment_length,
            "hop": self.hop,
            "signal_energy": self.signal_energy,
            "stft_energy": float(self.energy.sum()),
        }


@dataclass(frozen=True, eq=False)
class BandPower:
    """Energy of each frequency band over time and in total.

    Attributes
    ----------
    bands : list of (float, float)
        ``[lo_hz, hi_hz)`` band edges [Hz].
    times : numpy.ndarray
        Slice times [s].
    power : numpy.ndarray, shape (n_bands, n_time)
        Mean power in each band during each slice [unit^2].
    energy : numpy.ndarray
        Total energy per band [unit^2 s].
    share : numpy.ndarray
        Each band's fraction of the signal's total energy.
    """

    bands: list[tuple[float, float]]
    times: np.ndarray
    power: np.ndarray
    energy: np.ndarray
    share: np.ndarray
    total_energy: float
    #: Slices wholly inside the record (see :attr:`Spectrogram.interior`).
    interior: slice = field(default_factory=lambda: slice(None))

    def __repr__(self) -> str:
        shares = [
            f"{lo:g}-{hi:g} Hz {100 * s:.1f} %"
            for (lo, hi), s in zip(self.bands, self.share, strict=True)
        ]
        if len(shares) > 4:
            shares = [*shares[:3], f"... ({len(shares)} bands)"]
        return f"BandPower({', '.join(shares)}; {self.times.size} slices)"

    def plot(self, ax=None, **kwargs):
        """Power of each band over time, log scale; returns the matplotlib Figure.

        :func:`delaysusp.plotting.timefreq.plot_band_power_over_time` (imported
        here: the signals layer loads matplotlib only when a figure is wanted);
        ``kwargs`` its options (``signal``).
        """
        from ..plotting.timefreq import plot_band_power_over_time

        return plot_band_power_over_time(self, ax, **kwargs)[0]

    def to_dict(self) -> dict:
        return {
            "bands": [
                {"lo_hz": lo, "hi_hz": hi, "energy": float(e), "share": float(s)}
                for (lo, hi), e, s in zip(self.bands, self.energy, self.share, strict=True)
            ],
            "total_energy": self.total_energy,
        }


def _check_signal(x, fs: float) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 8:
        raise ValueError("signal must be 1-D with at least 8 samples")
    if not np.all(np.isfinite(x)):
        raise ValueError("signal contains non-finite values (a diverged simulation?)")
    if not (math.isfinite(fs) and fs > 0):
        raise ValueError(f"sampling rate must be > 0 [Hz], got {fs!r}")
    if fs < MIN_SAMPLING_RATE:
        raise ValueError(
            f"fs is the sampling rate [Hz]; got {fs:g}, did you pass a time step in s? "
            f"use fs = 1/{fs:g}"
        )
    return x


def default_segment_length(n_samples: int, fs: float) -> int:
    """Segment length: about 1/16 of the record, at least 0.25 s of samples, a multiple of 4.

    A quarter second resolves 4 Hz bins, enough to separate the body mode
    (~1.4 Hz) from the wheel-hop band (~12-15 Hz), and 16 slices per record
    show the transient's evolution.
    """
    n = max(int(round(0.25 * fs)), n_samples // 16, 16)
    n = min(n, n_samples)
    return n - (n % 4)  # hop = n/4 exactly: squared Hann windows then sum to a constant


def spectrogram(
    x,
    fs: float,
    *,
    segment_length: int | None = None,
    hop: int | None = None,
    window: str = "hann",
) -> Spectrogram:
    """STFT energy spectrogram of ``x`` sampled at ``fs`` [Hz].

    Parameters
    ----------
    x : array_like
        Signal samples [unit].
    fs : float
        Sampling rate [Hz], >= 1 (``fs = 1 / dt``: the rate, not the time step).
    segment_length : int, optional
        Window length [samples]; default :func:`default_segment_length`.
    hop : int, optional
        Hop between slices [samples]; default a quarter of the window (75 %
        overlap, so squared Hann windows sum to a constant and Parseval holds).
    window : str
        Any :func:`scipy.signal.get_window` name (periodic).

    Returns
    -------
    Spectrogram
        With ``energy.sum() == sum(x**2) / fs`` up to round-off when the
        squared window overlaps to a constant (checked; a ValueError says if not).
    """
    x = _check_signal(x, fs)
    nperseg = default_segment_length(x.size, fs) if segment_length is None else int(segment_length)
    if nperseg < 4 or nperseg > x.size:
        raise ValueError(f"segment_length must be in [4, {x.size}] samples, got {nperseg}")
    hop = max(nperseg // 4, 1) if hop is None else int(hop)
    if hop < 1 or hop > nperseg:
        raise ValueError(f"hop must be in [1, {nperseg}] samples, got {hop}")
    # imported here: scipy.signal takes 0.5-1.1 s to import (scipy 1.17), and only a
    # spectrogram needs it
    from scipy.signal import ShortTimeFFT, get_window

    win = get_window(window, nperseg, fftbins=True)
    sft = ShortTimeFFT(win, hop=hop, fs=fs, fft_mode="onesided", scale_to=None)
    # Sum over slices of the squared window at each sample: constant for a tight frame.
    coverage = np.zeros(nperseg + hop * (nperseg // hop + 2))
    for k in range(0, coverage.size - nperseg + 1, hop):
        coverage[k : k + nperseg] += win**2
    interior = coverage[nperseg : coverage.size - nperseg]
    c = float(np.mean(interior)) if interior.size else float(np.sum(win**2) / hop)
    if interior.size and np.ptp(interior) > 1e-9 * c:
        raise ValueError(
            f"window {window!r} with hop {hop} is not a tight frame (squared windows do not "
            "overlap to a constant); use hann with hop = segment_length/4"
        )
    S = sft.stft(x)
    mfft = sft.mfft
    weight = np.full(S.shape[0], 2.0)  # one-sided: fold negative frequencies
    weight[0] = 1.0
    if mfft % 2 == 0:
        weight[-1] = 1.0
    # sum_q w_q |S_qp|^2 = mfft * sum_k |x_k w_{k-p hop}|^2; summed over p: mfft c sum |x|^2.
    energy = weight[:, None] * np.abs(S) ** 2 / (mfft * c * fs)
    times = sft.t(x.size)
    first = sft.lower_border_end[1] - sft.p_min
    last = sft.upper_border_begin(x.size)[1] - sft.p_min
    return Spectrogram(
        times=times,
        frequencies=sft.f,
        energy=energy,
        delta_t=sft.delta_t,
        delta_f=sft.delta_f,
        method="stft",
        signal_energy=float(np.sum(x**2) / fs),
        window=window,
        segment_length=nperseg,
        hop=hop,
        interior=slice(first, max(last, first + 1)),
    )


def wavelet_scalogram(
    x,
    fs: float,
    *,
    frequencies=None,
    wavelet: str = "cmor1.5-1.0",
    decimate_to: int = 400,
) -> Spectrogram:
    """Continuous wavelet transform (complex Morlet) as an energy map.

    The CWT resolves low frequencies better than an STFT for short
    transients. Energies are scaled so they sum to the signal energy (the
    discretised CWT energy identity holds only approximately; this puts the
    map on the same footing as the STFT's). Time is decimated to at most
    ``decimate_to`` columns for display and band power.

    Parameters
    ----------
    frequencies : array_like, optional
        Analysis frequencies [Hz]; default 80 log-spaced from 0.2 Hz to 0.45 fs.
    """
    import pywt

    x = _check_signal(x, fs)
    if frequencies is None:
        frequencies = np.geomspace(0.2, 0.45 * fs, 80)
    frequencies = np.asarray(frequencies, dtype=float)
    if np.any(frequencies <= 0) or np.any(frequencies >= fs / 2):
        raise ValueError("CWT frequencies must lie in (0, fs/2)")
    scales = pywt.frequency2scale(wavelet, frequencies / fs)
    coef, freqs = pywt.cwt(x, scales, wavelet, sampling_period=1.0 / fs)
    # Energy density |W|^2 / a^2 da db up to the admissibility constant.
    density = np.abs(coef) ** 2 / scales[:, None]
    order = np.argsort(freqs)
    freqs, density, scales = freqs[order], density[order], scales[order]
    dlog = np.gradient(np.log(scales))
    cells = density * np.abs(dlog)[:, None]
    step = max(1, x.size // decimate_to)
    n_cols = x.size // step
    cells = cells[:, : n_cols * step].reshape(len(freqs), n_cols, step).sum(axis=2)
    times = (np.arange(n_cols) * step + 0.5 * step) / fs
    signal_energy = float(np.sum(x**2) / fs)
    total = cells.sum()
    energy = cells * (signal_energy / total) if total > 0 else cells
    return Spectrogram(
        times=times,
        frequencies=freqs,
        energy=energy,
        delta_t=step / fs,
        delta_f=float(np.mean(np.diff(freqs))) if freqs.size > 1 else 1.0,
        method="cwt",
        signal_energy=signal_energy,
        window=wavelet,
        segment_length=0,
        hop=step,
    )


def parse_bands(text: str) -> list[tuple[float, float]]:
    """``"0:20,20:40"`` -> ``[(0, 20), (20, 40)]`` [Hz]; ValueError names a bad band."""
    bands = []
    for part in text.split(","):
        part = part.strip()
        try:
            lo_text, hi_text = part.split(":")
            lo, hi = float(lo_text), float(hi_text)
        except ValueError:
            raise ValueError(f"bad band {part!r}: expected LO:HI in Hz, e.g. 0:20") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
            raise ValueError(f"bad band {part!r}: need 0 <= LO < HI, finite [Hz]")
        bands.append((lo, hi))
    check_bands(bands)
    return bands


def check_bands(bands: list[tuple[float, float]]) -> None:
    """Refuse band lists whose shares cannot add up: empty, or two bands that overlap.

    Bands ``[lo, hi)`` may touch (``0:20,20:40``) but not overlap
    (``0:20,10:30``): a bin in both would be counted twice and the shares would
    sum past 100 %. Order does not matter.

    Raises
    ------
    ValueError
        No band, a band that is not ``0 <= lo < hi`` (finite), or an overlap (named).
    """
    if len(bands) == 0:
        raise ValueError("no band given; expected LO:HI in Hz, e.g. 0:20")
    for lo, hi in bands:
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
            raise ValueError(f"bad band {lo:g}:{hi:g}: need 0 <= LO < HI, finite [Hz]")
    ordered = sorted(bands)
    for (lo1, hi1), (lo2, hi2) in zip(ordered, ordered[1:], strict=False):
        if lo2 < hi1:
            raise ValueError(
                f"bands {lo1:g}:{hi1:g} and {lo2:g}:{hi2:g} overlap, so their shares would "
                "sum past 100 %; give disjoint bands (each LO at or above the previous HI)"
            )


def default_bands(nyquist: float, width: float = 20.0) -> list[tuple[float, float]]:
    """20 Hz bands from 0 up to the Nyquist frequency [Hz]."""
    edges = np.arange(0.0, nyquist, width)
    return [(float(lo), float(min(lo + width, nyquist))) for lo in edges]


def band_power(spec: Spectrogram, bands: list[tuple[float, float]]) -> BandPower:
    """Energy of each band ``[lo, hi)`` [Hz] over time and in total.

    A bin belongs to the band containing its centre frequency; the highest
    band also takes a bin exactly at its upper edge (Nyquist). The bands must
    not overlap (:func:`check_bands`), so that the shares sum to at most 1.
    """
    check_bands(bands)
    f = spec.frequencies
    top = max(hi for _, hi in bands)
    power, energy = [], []
    for lo, hi in bands:
        mask = (f >= lo) & ((f < hi) | ((hi == top) & (f <= hi * (1 + 1e-12))))
        e_t = spec.energy[mask].sum(axis=0)
        energy.append(e_t.sum())
        power.append(e_t / spec.delta_t)
    total = spec.signal_energy
    energy_arr = np.array(energy)
    share = energy_arr / total if total > 0 else np.zeros_like(energy_arr)
    return BandPower(
        bands=list(bands),
        times=spec.times,
        power=np.array(power),
        energy=energy_arr,
        share=share,
        total_energy=total,
        interior=spec.interior,
    )
