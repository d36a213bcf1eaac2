"""The helper process of ``reproduce``: same results as in-process, failures reach the caller."""

from __future__ import annotations

import math

import numpy as np
import pytest

from delaysusp.report.worker import HelperDied, HelperProcess, free_cores, report_worker
from delaysusp.studies.paper.spectra import signal_spectra


@pytest.fixture(scope="module")
def helper():
    with report_worker(enabled=True) as h:
        yield h


def _records():
    rng = np.random.default_rng(7)
    dt = 1e-3
    names = ("body_acceleration", "suspension_travel", "tire_load")
    return [(tau, dt, {n: rng.standard_normal(4000) for n in names}) for tau in (0.024, 0.026)]


def test_spectra_in_the_helper_equal_those_computed_here(helper):
    records = _records()
    there = helper.submit(signal_spectra, records).result(timeout=120)
    here = signal_spectra(records)
    assert len(there) == len(here) == 6
    for a, b in zip(there, here, strict=True):
        assert (a.signal.name, a.tau) == (b.signal.name, b.tau)
        np.testing.assert_array_equal(a.spectrogram.energy, b.spectrogram.energy)
        np.testing.assert_array_equal(a.band_power.power, b.band_power.power)


def test_an_error_in_the_helper_is_raised_by_the_future(helper):
    with pytest.raises(ValueError, match="math domain error"):
        helper.submit(math.sqrt, -1.0).result(timeout=60)
    assert helper.submit(math.sqrt, 4.0).result(timeout=60) == 2.0  # it keeps serving


def test_a_dead_helper_fails_its_tasks_with_helper_died():
    h = HelperProcess()
    try:
        h._proc.kill()
        h._proc.wait()
        with pytest.raises(HelperDied):
            h.submit(math.sqrt, 4.0).result(timeout=60)
        with pytest.raises(HelperDied):  # and every later one, at once
            h.submit(math.sqrt, 9.0).result(timeout=5)
    finally:
        h.shutdown()


def test_no_helper_when_disabled_and_free_cores_is_a_share():
    with report_worker(enabled=False) as h:
        assert h is None
    assert 0.0 <= free_cores()
