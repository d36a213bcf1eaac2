"""Does a well-chosen delay improve comfort? The paper's remark, as numbers.

:func:`comfort_vs_delay` gives the ISO 2631-1 comfort ``a_w`` of one setting
over delays, with exact stability, and the best delay -- with the caveat that
the delay is a property of the hardware, rarely a design choice.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..analysis.law_stability import law_stability
from ..model.control_laws import ControlLaw
from ..model.quarter_car import QuarterCar
from ..model.roads import Road
from .design import evaluate, map_threads

__all__ = ["DelayStudy", "comfort_vs_delay"]


@dataclass
class DelayStudy:
    """``a_w`` of one setting over delays (the paper's claim, as numbers).

    Attributes
    ----------
    law : ControlLaw
    taus : ndarray
        [s].
    comfort : ndarray
        ``a_w`` [m/s^2] (NaN where the run diverged).
    stable : ndarray of bool or None
        Exact stability of the ideal law at each delay (None for switching laws).
    best_tau : float
        Delay with the lowest ``a_w`` among stable, non-diverged runs [s].
    improvement_over_zero_delay : float
        ``1 - a_w(best_tau) / a_w(0)`` (the first delay of ``taus`` if 0 is not in it).
    caveat : str
    """

    law: ControlLaw
    taus: np.ndarray
    comfort: np.ndarray
    stable: np.ndarray | None
    best_tau: float
    improvement_over_zero_delay: float
    caveat: str = (
        "the delay is a property of the sensor, controller and valve, rarely a design "
        "choice; a delay that helps one road and speed may not help another, and it "
        "narrows the stability margin"
    )

    def __repr__(self) -> str:
        return (
            f"DelayStudy({self.law.name}, {self.taus.size} delays, best tau {self.best_tau:g} s, "
            f"{self.improvement_over_zero_delay:.1%} over tau = {self.taus[0]:g} s)"
        )

    def to_dict(self) -> dict:
        return {
            "law": self.law.to_dict(),
            "taus_s": self.taus.tolist(),
            "weighted_rms_body_acceleration": [
                None if not np.isfinite(v) else float(v) for v in self.comfort
            ],
            "stable": None if self.stable is None else self.stable.tolist(),
            "best_tau_s": self.best_tau,
            "improvement_over_zero_delay": self.improvement_over_zero_delay,
            "caveat": self.caveat,
        }


def comfort_vs_delay(
    car: QuarterCar,
    law: ControlLaw,
    taus: Sequence[float],
    road: Road,
    duration: float,
    *,
    workers: int | None = None,
) -> DelayStudy:
    """``a_w`` of ``law`` over ``taus`` [s], with exact stability and the best delay."""
    workers = int(workers or os.cpu_count() or 1)
    t = np.asarray(taus, dtype=float)
    evs = map_threads(lambda tau: evaluate(car, law, tau, road, duration), t, workers)
    comfort = np.array([e.comfort if not e.diverged else np.nan for e in evs])
    stable = None
    ok = np.array([not e.diverged for e in evs])
    if law.linear_law and not law.semiactive:
        analysis = law_stability(car, law, max(float(t.max()), 1e-6)).analysis
        stable = np.array([analysis.is_stable_at(float(v)) for v in t])
        ok &= stable
    if not np.any(ok):
        return DelayStudy(law, t, comfort, stable, math.nan, math.nan)
    masked = np.where(ok, comfort, np.inf)
    best = int(np.argmin(masked))
    return DelayStudy(law, t, comfort, stable, float(t[best]), 1.0 - masked[best] / comfort[0])
