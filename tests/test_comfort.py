import numpy as np
import pytest

from delaysusp.signals.comfort import (
    weighted_rms,
    weighted_rms_fast,
    weighted_rms_from_psd,
    wk_weighting,
)

# ISO 2631-1:1997 Table 3, W_k weighting factors (x 1000 in the standard), at the
# nominal one-third-octave frequencies [Hz].
ISO_2631_WK = {
    0.5: 0.418,
    0.63: 0.459,
    0.8: 0.477,
    1.0: 0.482,
    1.25: 0.484,
    1.6: 0.494,
    2.0: 0.531,
    2.5: 0.631,
    3.15: 0.804,
    4.0: 0.967,
    5.0: 1.039,
    6.3: 1.054,
    8.0: 1.036,
    10.0: 0.988,
    12.5: 0.902,
    16.0: 0.768,
    20.0: 0.636,
    25.0: 0.513,
    31.5: 0.405,
    40.0: 0.314,
    50.0: 0.246,
    63.0: 0.186,
    80.0: 0.132,
    100.0: 0.0887,
}


@pytest.mark.parametrize("f,gain", sorted(ISO_2631_WK.items()))
def test_wk_gain_matches_the_standards_table(f, gain):
    # the table is rounded to three digits; 0.5 % covers that rounding
    assert abs(wk_weighting(f)) == pytest.approx(gain, rel=5e-3, abs=5e-4)


def test_weighted_rms_of_a_sine_is_gain_times_rms():
    fs, f, amplitude = 500.0, 5.0, 2.0
    t = np.arange(0, 60.0, 1 / fs)
    a = amplitude * np.sin(2 * np.pi * f * t)
    expected = abs(wk_weighting(f)) * amplitude / np.sqrt(2)
    # filter transient (0.4 Hz high pass) decays in a few seconds of 60
    assert weighted_rms(a, 1 / fs) == pytest.approx(expected, rel=0.02)


def test_weighted_rms_from_psd_of_white_band():
    f = np.linspace(0.0, 200.0, 20001)
    psd = np.where((f >= 4.0) & (f <= 8.0), 1.0, 0.0)
    gain = np.ones_like(f)
    expected = np.sqrt(np.trapezoid(np.abs(wk_weighting(f)) ** 2 * psd, f))
    assert weighted_rms_from_psd(f, gain, psd) == pytest.approx(expected)
    assert 1.9 < expected < 2.2  # |W_k| ~ 1 between 4 and 8 Hz, sqrt(4 Hz) = 2


def test_weighted_rms_rejects_bad_input():
    with pytest.raises(ValueError):
        weighted_rms([1.0, np.nan, 2.0], 0.01)
    with pytest.raises(ValueError):
        weighted_rms([1.0, 2.0], 0.0)


@pytest.mark.parametrize("dt", [1e-3, 7e-4, 5e-3])
def test_fast_filter_matches_lsim(dt):
    # the deliberate pair: the modal filter (signals/modal_filter.py) vs scipy.signal.lsim
    t = np.arange(0.0, 8.0, dt)
    rng = np.random.default_rng(7)
    a = (
        np.sin(2 * np.pi * 1.3 * t)
        + 0.5 * np.sin(2 * np.pi * 11.0 * t)
        + 0.1 * rng.normal(size=t.size)
    )
    assert weighted_rms_fast(a, dt) == pytest.approx(weighted_rms(a, dt), rel=1e-9)
