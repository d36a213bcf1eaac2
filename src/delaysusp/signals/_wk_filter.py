"""Compiled recursive filter for the ISO 2631-1 W_k weighting (numba).

The discrete state space comes from :func:`delaysusp.signals.comfort.wk_discrete`;
:func:`delaysusp.signals.comfort.weighted_rms_fast` runs it. Deliberate pair:
:func:`delaysusp.signals.comfort.weighted_rms` filters the same record with
:func:`scipy.signal.lsim`, and the tests compare the two.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["ss_filter"]


@njit(cache=True, nogil=True)
def ss_filter(ad, bd, cd, dd, u):
    """Discrete single-input single-output state space ``x+ = Ad x + Bd u``, ``y = Cd x + Dd u``.

    From rest; used for the W_k comfort filter (:func:`delaysusp.signals.comfort.weighted_rms_fast`).
    """
    n = ad.shape[0]
    x = np.zeros(n)
    xn = np.empty(n)
    y = np.empty(u.shape[0])
    for k in range(u.shape[0]):
        acc = dd * u[k]
        for i in range(n):
            acc += cd[i] * x[i]
        y[k] = acc
        for i in range(n):
            s = bd[i] * u[k]
            for j in range(n):
                s += ad[i, j] * x[j]
            xn[i] = s
        for i in range(n):
            x[i] = xn[i]
    return y
