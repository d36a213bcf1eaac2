"""Spectrograms and band powers of Figs. 5-7: :func:`signal_spectra`.

Apart from :mod:`.study` so that a helper process can run it with few imports
(:mod:`delaysusp.report.worker`): ``scipy.signal``, the result types, no solver.
"""

from __future__ import annotations

from ...model.outputs import OUTPUTS
from ...signals.timefreq import band_power, spectrogram
from .results import SignalSpectrum

__all__ = ["BAND_EDGES", "signal_spectra"]

#: Frequency bands [Hz] for Figs. 5-7 (the paper's 0-20 Hz first); the last ends at Nyquist.
BAND_EDGES = (0.0, 20.0, 40.0, 100.0)


def signal_spectra(records) -> tuple[SignalSpectrum, ...]:
    """Spectrogram and band power of each output at each delay (Figs. 5-7).

    Parameters
    ----------
    records : list of (float, float, dict)
        ``(tau [s], dt [s], {output name: samples})`` per simulation, as
        :func:`run_study` hands them over (to a helper process, if it has one).

    Returns
    -------
    tuple of SignalSpectrum
        Delay-major, outputs in the order of :data:`~delaysusp.model.outputs.OUTPUTS`.
    """
    out = []
    for tau, dt, signals in records:
        fs = 1.0 / dt
        bands = [(lo, hi) for lo, hi in zip(BAND_EDGES[:-1], BAND_EDGES[1:], strict=True)]
        bands.append((BAND_EDGES[-1], fs / 2))
        for q in OUTPUTS:
            spec = spectrogram(signals[q.name], fs)
            out.append(SignalSpectrum(q, tau, spec, band_power(spec, bands)))
    return tuple(out)
