"""The modal first-order-hold filter (:mod:`delaysusp.signals.modal_filter`) against scipy.

Independent references: :func:`scipy.signal.lsim` (the analogue filter, exact
for a piecewise-linear input, on the expanded transfer function) and
:func:`scipy.signal.dlsim` on scipy's own ``cont2discrete(method="foh")``.
"""

from __future__ import annotations

import numpy as np
import pytest

from delaysusp.signals import comfort
from delaysusp.signals.modal_filter import modal_filter, phi_functions

sps = pytest.importorskip("scipy.signal")


@pytest.mark.parametrize("name", ["W_k", "W_d", "W_e"])
def test_poles_and_residues_rebuild_the_transfer_function(name):
    """sum r_i / (s - p_i) equals num/den of ISO 2631-1 eq. (A.1)-(A.4) on the jw axis."""
    poles, residues = comfort.weighting_modes(name)
    num, den = comfort.weighting_transfer_function(name)
    s = 2j * np.pi * np.geomspace(0.05, 400.0, 60)
    partial = np.sum(residues[None, :] / (s[:, None] - poles[None, :]), axis=1)
    np.testing.assert_allclose(partial, np.polyval(num, s) / np.polyval(den, s), rtol=1e-11)


@pytest.mark.parametrize("name", ["W_k", "W_d", "W_e"])
@pytest.mark.parametrize("dt", [1e-5, 2.5e-4, 7e-4, 0.01, 0.1])
def test_filter_equals_lsim_sample_by_sample(name, dt):
    """White noise plus a bump, 3000 samples: every sample to 1e-9 of the record's peak."""
    rng = np.random.default_rng(int(dt * 1e6) + len(name))
    t = np.arange(3000) * dt
    u = rng.normal(size=t.size) + 3.0 * np.exp(-(((t - t[-1] / 3) / (50 * dt)) ** 2))
    _, ref, _ = sps.lsim(comfort.weighting_transfer_function(name), u, t)
    y = modal_filter(*comfort.weighting_modes(name), u, dt)
    assert np.max(np.abs(y - ref)) <= 1e-9 * np.max(np.abs(ref))
    assert comfort.weighted_rms_fast(u, dt, weighting=name) == pytest.approx(
        comfort.weighted_rms(u, dt, weighting=name), rel=1e-9
    )


def test_long_record_equals_lsim_and_scipy_discrete_filter():
    """200,000 samples (the doubling scan's 18 passes) against lsim, and dlsim of scipy's FOH model.

    scipy's ``cont2discrete(method="foh")`` on the 8th-order controller
    canonical form carries ~3e-9 of the peak itself (measured against lsim):
    it is held to 1e-8, lsim to 1e-12.
    """
    dt = 1e-3
    u = np.random.default_rng(5).normal(size=200_000)
    u[0] = 0.0  # dlsim's zero state is the shifted FOH state x - Gamma2 u: rest only if u[0] = 0
    y = modal_filter(*comfort.weighting_modes("W_k"), u, dt)
    _, exact, _ = sps.lsim(comfort.wk_transfer_function(), u, np.arange(u.size) * dt)
    assert np.max(np.abs(y - exact)) <= 1e-12 * np.max(np.abs(exact))
    *sysd, _ = sps.cont2discrete(sps.tf2ss(*comfort.wk_transfer_function()), dt, method="foh")
    _, ref, _ = sps.dlsim((*sysd, dt), u)
    assert np.max(np.abs(y - ref[:, 0])) <= 1e-8 * np.max(np.abs(ref))


def test_phi_functions_series_and_closed_form_agree_where_they_meet():
    """At |a| = 0.1 the series branch and (e^a - 1)/a, (e^a - 1 - a)/a^2 agree to rounding."""
    a = 0.1 * np.exp(1j * np.linspace(0, 2 * np.pi, 17))
    below, above = a * (1 - 1e-12), a * (1 + 1e-12)
    for lo, hi in zip(phi_functions(below), phi_functions(above), strict=True):
        np.testing.assert_allclose(lo, hi, rtol=1e-11)
    # phi_1(0) = 1, phi_2(0) = 1/2 exactly
    p1, p2 = phi_functions(np.array([0.0]))
    assert p1[0] == 1.0 and p2[0] == 0.5


def test_first_order_mode_by_hand():
    """H = 1/(s + 2) on a ramp u = t: y(t) = t/2 - 1/4 + e^(-2t)/4 (exact for FOH)."""
    dt = 0.05
    t = np.arange(200) * dt
    y = modal_filter([-2.0 + 0j], [1.0 + 0j], t, dt)
    np.testing.assert_allclose(y, t / 2 - 0.25 + np.exp(-2 * t) / 4, rtol=0, atol=1e-14)
