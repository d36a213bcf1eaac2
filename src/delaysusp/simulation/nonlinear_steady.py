"""The steady self-excited oscillation of a nonlinear delay system, by long simulation.

:func:`simulated_steady_state` runs a :class:`~delaysusp.model.nonlinear.NonlinearDDE`
on a flat road (:func:`~delaysusp.simulation.nonlinear.simulate_nonlinear`) from a
kicked equilibrium and measures the oscillation it settles into: half the
peak-to-peak of each output and the period, over the last quarter of the run.
It is the independent cross-check of the periodic orbits of
:mod:`delaysusp.analysis.limit_cycle` (collocation).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.nonlinear import NonlinearDDE

__all__ = ["simulated_steady_state"]


def simulated_steady_state(
    system: NonlinearDDE, tau: float, duration: float, *, kick: float = 2.0, dt=None
) -> tuple[dict[str, float], float | None]:
    """Half peak-to-peak of each output and the period over the last quarter of a long run.

    The run (:func:`~delaysusp.simulation.nonlinear.simulate_nonlinear`, flat road)
    starts from the equilibrium with the first velocity state kicked by ``kick``
    [m/s] (2 m/s of wheel velocity asks 2600 N of a 1300 N*s/m damper: past a
    2000 N limit at once, instead of a slow linear growth from a small start);
    a run that decays gives amplitudes near 0 and period ``None``; a run that
    diverges gives ``inf`` amplitudes and period ``None``. The cross-check of
    :func:`~delaysusp.analysis.limit_cycle.limit_cycle_sweep`'s orbits.

    Returns
    -------
    (dict of str -> float, float or None)
    """
    from .nonlinear import simulate_nonlinear  # here: nonlinear re-exports this module

    x0 = np.array(system.equilibrium, float)
    x0[min(2, system.n - 1)] += kick
    sim = simulate_nonlinear(system, tau, duration, history=x0, dt=dt)
    if sim.diverged:
        return {k: math.inf for k in system.output_names}, None
    keep = sim.t >= 0.75 * sim.t[-1]
    y = sim.outputs[:, keep]
    amp = {
        k: 0.5 * float(row.max() - row.min()) for k, row in zip(system.output_names, y, strict=True)
    }
    ref = y[1] - y[1].mean() if system.p > 1 else y[0] - y[0].mean()
    t = sim.t[keep]
    up = np.nonzero((ref[:-1] < 0) & (ref[1:] >= 0))[0]
    if len(up) < 3 or np.ptp(ref) < 1e-12:
        return amp, None
    cross = t[up] - ref[up] * (t[up + 1] - t[up]) / (ref[up + 1] - ref[up])
    return amp, float((cross[-1] - cross[0]) / (len(cross) - 1))
