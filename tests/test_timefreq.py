import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from delaysusp.signals.timefreq import (
    band_power,
    default_bands,
    parse_bands,
    spectrogram,
    wavelet_scalogram,
)


@settings(max_examples=40, deadline=None)
@given(
    n=st.integers(256, 6000),
    fs=st.floats(100.0, 5000.0),
    seed=st.integers(0, 2**31),
    seg=st.sampled_from([None, 32, 64, 100, 256]),
)
def test_parseval_stft_energy_equals_signal_energy(n, fs, seed, seg):
    x = np.random.default_rng(seed).normal(size=n) * 3.0 + 1.0
    spec = spectrogram(x, fs, segment_length=seg if seg is None or seg <= n else None)
    assert spec.energy.sum() == pytest.approx(np.sum(x**2) / fs, rel=1e-10)


@pytest.mark.parametrize("f0", [3.0, 17.0, 55.0, 150.0])
def test_pure_tone_lands_in_its_band(f0):
    fs = 1000.0
    t = np.arange(0, 8.0, 1 / fs)
    x = np.sin(2 * np.pi * f0 * t)
    bands = default_bands(fs / 2)
    share = band_power(spectrogram(x, fs), bands).share
    home = int(f0 // 20)
    assert share[home] > 0.97
    if f0 < 100:  # the Morlet CWT is for low frequencies; its bandwidth grows with f
        assert np.argmax(band_power(wavelet_scalogram(x, fs), bands).share) == home


def test_band_shares_sum_to_one_over_full_coverage():
    fs = 800.0
    x = np.random.default_rng(1).normal(size=4000)
    bp = band_power(spectrogram(x, fs), default_bands(fs / 2))
    assert bp.share.sum() == pytest.approx(1.0, rel=1e-10)
    # band power integrates over time to band energy
    np.testing.assert_allclose(bp.power.sum(axis=1) * (bp.times[1] - bp.times[0]), bp.energy)


def test_parse_bands():
    assert parse_bands("0:20, 20:40,40:100") == [(0.0, 20.0), (20.0, 40.0), (40.0, 100.0)]
    for bad in ("0-20", "20:10", "a:b", "0:inf", "-1:3", "0:20,,20:40", "0:20,"):
        with pytest.raises(ValueError, match="band"):
            parse_bands(bad)


@pytest.mark.parametrize(
    "text,pair",
    [
        ("0:20,10:30", "0:20 and 10:30"),
        ("20:40,0:25", "0:25 and 20:40"),
        ("0:20,0:20", "0:20 and 0:20"),
    ],
)
def test_overlapping_bands_are_refused(text, pair):
    """Shares of overlapping bands would sum past 100 %; touching bands are fine."""
    with pytest.raises(ValueError, match=f"bands {pair} overlap"):
        parse_bands(text)
    assert parse_bands("20:40,0:20") == [(20.0, 40.0), (0.0, 20.0)]
    spec = spectrogram(np.random.default_rng(0).normal(size=800), 200.0)
    with pytest.raises(ValueError, match="overlap"):
        band_power(spec, [(0.0, 20.0), (10.0, 30.0)])
    with pytest.raises(ValueError, match="no band"):
        band_power(spec, [])


def test_non_finite_signal_rejected():
    with pytest.raises(ValueError, match="non-finite"):
        spectrogram(np.array([0.0] * 10 + [np.inf] * 10), 100.0)


def test_psd_db_never_infinite():
    spec = spectrogram(np.zeros(1000), 100.0)
    assert np.all(np.isfinite(spec.psd_db()))
