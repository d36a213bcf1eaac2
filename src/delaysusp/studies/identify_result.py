"""The record of an identification: estimates, intervals, fit quality and the delay margin.

:class:`IdentificationResult` is what :func:`delaysusp.studies.identify.identify`
returns: the identified parameters of the quarter car (eq. 1 of Wang, Luo &
Zhang 2023) with their profile-likelihood intervals, the fitted signals, and
the verdict on the identified delay's margin to the critical delay. It holds
and presents the numbers (``verdict``, ``to_dict``, ``plot``); it computes
nothing of the fit.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model.parameters import CAR_PARAMETERS, DELAY
from ..model.quarter_car import QuarterCar
from .identify_record import MEASURED, MeasuredRecord

__all__ = ["FITTABLE", "IdentificationResult", "POOR_FIT_R2"]

#: Parameters :func:`~delaysusp.studies.identify.identify` can fit: the delay and every
#: field of :class:`QuarterCar`.
FITTABLE: tuple[str, ...] = ("tau", *(p.name for p in CAR_PARAMETERS))
_UNITS = {"tau": DELAY.unit, **{p.name: p.unit for p in CAR_PARAMETERS}}
#: ``R^2`` below which an output counts as poorly fitted (a warning of the result).
POOR_FIT_R2 = 0.5


@dataclass(frozen=True, eq=False)
class IdentificationResult:
    """Identified parameters, their intervals, the fit and the delay margin.

    Attributes
    ----------
    record : MeasuredRecord
        The data fitted.
    fitted_names : tuple of str
        The parameters fitted (:data:`FITTABLE` names), in order.
    estimates : dict of str -> float
        Their estimates [SI].
    intervals : dict of str -> (float, float)
        Profile-likelihood confidence intervals [SI].
    at_bound : dict of str -> (bool, bool)
        Whether each end of the interval is the search bound (the data leave it open).
    bounds, starts : dict of str -> ...
        Search bounds and the start values given [SI].
    standard_errors : dict of str -> float
        Linearised (Wald) standard errors, for reference [SI].
    confidence : float
        Level of the intervals.
    noise, noise_source : dict of str -> ...
        Noise level per output [its unit] and ``"estimated"`` or ``"given"``.
    residual_rms, r_squared : dict of str -> float
        RMS of measured minus fitted [unit] and ``1 - SS_res / SS_tot`` per output
        (over the samples in the cost: after ``skip``).
    fitted : dict of str -> ndarray
        The fitted model's outputs at the record's times.
    car : QuarterCar
        The car with the identified (and the fixed) parameters.
    tau : float
        Identified (or fixed) delay [s].
    critical_delay : float or None
        Exact critical delay at ``car`` [s]; ``None``: stable for every delay.
    margin, margin_interval : float or None, (float, float) or None
        ``critical_delay - tau`` [s] and its linearised interval.
    chi2, dof : float, int
        Weighted cost at the optimum and ``N - p``.
    simulations : int
        Simulations run (grid, fit, intervals).
    grid_points : int
        Of them, the warm-start grid's.
    grid_start : dict of str -> float
        The grid's best point, the fit's start [SI].
    success : bool
        The optimizer's status.
    message : str
    dt : float
        The fit's integration step [s].
    elapsed : float
        Wall time [s].
    skip : float
        Lead-in left out of the cost [s].
    margin_open : tuple of str
        Fitted parameters the margin depends on whose interval reaches a search
        bound: then ``margin_interval`` is ``None`` (the record does not determine it).
    stable_window : (float, float) or None
        The stable delay interval [s] holding ``tau`` at ``car`` (exact crossing
        analysis); ``None`` when ``tau`` is in none. Past ``tau*`` the car can be
        stable again in a later window (c_r = 1300 N*s/m: 51.7-91.5 ms).
    damper : dict or None
        The nonlinear damper model fitted with (``to_dict``), ``None``: the paper's.
    linearized : bool
        The critical delay is known: the linear damper, or a model with a
        small-motion linearization (else ``critical_delay`` is ``None``).
    warnings : tuple of str
        What makes the result doubtful: a poor fit (``R^2`` below
        :data:`POOR_FIT_R2`: a side minimum of the delay's cost or the wrong
        model), an optimizer that did not converge.
    """

    record: MeasuredRecord
    fitted_names: tuple[str, ...]
    estimates: dict[str, float]
    intervals: dict[str, tuple[float, float]]
    at_bound: dict[str, tuple[bool, bool]]
    bounds: dict[str, tuple[float, float]]
    starts: dict[str, float]
    standard_errors: dict[str, float]
    confidence: float
    noise: dict[str, float]
    noise_source: dict[str, str]
    residual_rms: dict[str, float]
    r_squared: dict[str, float]
    fitted: dict[str, np.ndarray] = field(repr=False)
    car: QuarterCar
    tau: float
    critical_delay: float | None
    margin: float | None
    margin_interval: tuple[float, float] | None
    chi2: float
    dof: int
    simulations: int
    grid_points: int
    grid_start: dict[str, float]
    success: bool
    message: str
    dt: float
    elapsed: float
    skip: float = 0.0
    margin_open: tuple[str, ...] = ()
    stable_window: tuple[float, float] | None = None
    damper: dict | None = None
    linearized: bool = True
    warnings: tuple[str, ...] = ()

    def __repr__(self) -> str:
        est = ", ".join(f"{k}={v:.6g}" for k, v in self.estimates.items())
        margin = "none" if self.margin is None else f"{self.margin * 1e3:.3g} ms"
        return f"IdentificationResult({est}, margin {margin}, {self.simulations} simulations)"

    @property
    def margin_ms(self) -> float | None:
        """``critical_delay - tau`` [ms] (``None``: stable for every delay)."""
        return None if self.margin is None else self.margin * 1e3

    @property
    def verdict(self) -> str:
        """One sentence: is the identified damper inside its stable delay range, by how much."""
        if self.critical_delay == 0.0:
            return (
                "UNSTABLE at every delay: the identified car is not asymptotically stable "
                "even without delay"
            )
        if not self.linearized:
            return (
                "no critical delay: the damper model has no small-motion linearization "
                "(the exact crossing analysis needs one)"
            )
        if self.critical_delay is None:
            return (
                "stable for every delay at the identified c_r (below the delay-independent "
                "limit): no critical delay"
            )
        m = self.margin_ms
        w = self.stable_window
        if m < 0 and w is not None and w[0] > 0:  # past tau*, in a later stable window
            lo_ms, hi_ms = (self.tau - w[0]) * 1e3, (w[1] - self.tau) * 1e3
            return (
                f"stable, but past the critical delay ({-m:.3f} ms beyond it): in the later "
                f"stable window {w[0] * 1e3:.3f} .. {w[1] * 1e3:.3f} ms, {lo_ms:.3f} ms from "
                f"its lower and {hi_ms:.3f} ms from its upper end; a drift of the delay "
                "either way destabilises it"
            )
        if self.margin_open:
            return (
                f"undetermined: the margin is {m:.3f} ms at the estimates, but the record does "
                f"not bound {', '.join(self.margin_open)} (its interval reaches the search bound)"
            )
        lo, hi = (v * 1e3 for v in self.margin_interval) if self.margin_interval else (m, m)
        level = f"{self.confidence * 100:g} %"
        if lo > 0:
            return f"stable: the delay is {m:.3f} ms below the critical delay ({level} interval {lo:.3f} .. {hi:.3f} ms)"
        if hi < 0:
            return f"UNSTABLE: the delay is {-m:.3f} ms beyond the critical delay ({level} interval {lo:.3f} .. {hi:.3f} ms)"
        return f"undecided: the margin {m:.3f} ms has a {level} interval {lo:.3f} .. {hi:.3f} ms that includes 0"

    def to_dict(self) -> dict:
        """JSON-ready: the keys named in the CLI's help."""
        return {
            "estimates": dict(self.estimates),
            "confidence_intervals": {k: list(v) for k, v in self.intervals.items()},
            "interval_at_bound": {k: list(v) for k, v in self.at_bound.items()},
            "confidence_level": self.confidence,
            "interval_method": "profile likelihood (chi2 with 1 degree of freedom)",
            "standard_errors": dict(self.standard_errors),
            "bounds": {k: list(v) for k, v in self.bounds.items()},
            "starts": dict(self.starts),
            "grid_start": dict(self.grid_start),
            "units": {k: _UNITS[k] for k in self.fitted_names},
            "noise": dict(self.noise),
            "noise_source": dict(self.noise_source),
            "residual_rms": dict(self.residual_rms),
            "r_squared": dict(self.r_squared),
            "output_units": {q.name: q.unit for q in MEASURED if q.name in self.noise},
            "critical_delay": self.critical_delay,
            "margin_ms": self.margin_ms,
            "margin_ms_interval": (
                None if self.margin_interval is None else [v * 1e3 for v in self.margin_interval]
            ),
            "margin_interval_method": "delta method (linearised)",
            "margin_open": list(self.margin_open),
            "damper": self.damper,
            "warnings": list(self.warnings),
            "stable_window": None if self.stable_window is None else list(self.stable_window),
            "verdict": self.verdict,
            "tau": self.tau,
            "model": self.car.to_dict(),
            "chi2": self.chi2,
            "dof": self.dof,
            "simulations": self.simulations,
            "grid_points": self.grid_points,
            "success": self.success,
            "message": self.message,
            "dt_s": self.dt,
            "skip_s": self.skip,
            "record": self.record.to_dict(),
            "elapsed_s": self.elapsed,
        }

    def plot(self, **kwargs):
        """Measured against fitted signals (:func:`delaysusp.plotting.identify.plot_identification`)."""
        from ..plotting.identify import plot_identification

        fig, _ = plot_identification(self, **kwargs)
        return fig
