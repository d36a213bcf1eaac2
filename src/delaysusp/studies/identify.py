"""The damper's delay (and any other quarter-car parameter) identified from a test record.

:func:`identify` fits the delay ``tau`` and chosen parameters of the quarter car
(eq. 1 of Wang, Luo & Zhang 2023) to a measured record
(:mod:`delaysusp.studies.identify_record`: time, input, any of body
acceleration, suspension travel, damper force, total damper force, tire load)
and reports how far
the identified delay is from the critical delay at the identified damping.

Method
------
* **Model.** The record's input, as the natural cubic spline of its samples (the
  ``csv`` road, :class:`~delaysusp.model.roads.ProfileRoad`), drives the car
  from rest; :func:`~delaysusp.simulation.system.simulate_system` (RK4 with
  the Hermite extension, compiled) gives the outputs at the record's samples.
  Its step is the record's step divided by an integer, fixed for the whole fit
  so that the cost is a smooth function of the parameters, and no longer than
  the library's default step (:func:`~delaysusp.simulation.integrate.default_step`,
  phase error below 4e-5 rad over the record). The input's own frequency does
  not limit it: between samples the input is a cubic, which RK4's Simpson-like
  stages integrate exactly.
* **Cost.** Weighted least squares ``chi2 = sum_k sum_i ((y_k,i - yhat_k,i) /
  sigma_k)^2`` over the outputs ``k``: the Gaussian log-likelihood with one noise
  level ``sigma_k`` per output. A given ``sigma_k`` is held; otherwise it is
  estimated with the parameters (first pass weighted by each output's RMS,
  then ``sigma_k^2 = SS_k / (N_k - p N_k / N)`` from the residuals and the fit
  repeated until ``sigma`` settles: the maximum-likelihood estimate with
  unknown variances).
* **Warm start.** A coarse grid over the bounds (at most ``grid_points``
  points, one integer-fraction step 4x coarser than the fit's) picks the start;
  the delay's cost has side minima a wheel-hop period apart, which a local
  method started far away can fall into.
* **Fit.** :func:`scipy.optimize.least_squares` (trust-region reflective, within
  the bounds), in coordinates scaled to ``[0, 1]`` over each bound, with a
  forward-difference Jacobian.
* **Confidence intervals: profile likelihood** (Venzon & Moolgavkar 1988). The
  interval of ``theta_j`` is the set where ``min over the others chi2 -
  chi2_min <= chi2_1(level)`` (3.84 for 95 %, Wilks' theorem), the noise held
  at its estimate. Why not the linearised (Wald) interval: the delay enters the
  response as a phase ``exp(-i omega tau)``, so the cost is not quadratic in
  it and the interval need not be symmetric. Why not the bootstrap: each
  resample is a whole fit (~30 simulations), hundreds of them are needed, and
  a time series' residuals need a block bootstrap; the profile costs a few
  dozen simulations per end. An end that reaches the search bound is
  reported as such (the data do not bound it).
* **Verdict.** The exact critical delay ``tau*`` at the identified parameters
  (:func:`~delaysusp.analysis.stability.quarter_car_stability`: the first
  destabilising crossing) and the margin ``tau* - tau_hat`` [ms]; its interval
  is linearised (delta method on the fit's covariance, ``d tau* / d theta`` by
  central differences of the exact analysis).

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
.. [2] Venzon D.J., Moolgavkar S.H. "A method for computing profile-likelihood-based
   confidence intervals". Applied Statistics 37(1): 87-94, 1988.
.. [3] Bates D.M., Watts D.G. "Nonlinear Regression Analysis and Its Applications".
   Wiley 1988, ch. 6 (profile t, likelihood intervals).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping, Sequence
from statistics import NormalDist

import numpy as np

from .._util.progress import ProgressCallback
from ..model.parameters import CAR_PARAMETERS, DELAY
from ..model.quarter_car import QuarterCar
from .identify_fit import FitProblem, damper_for, fit_subset, grid_start, model_step, profile_end
from .identify_record import MIN_SAMPLES, MeasuredRecord
from .identify_result import FITTABLE, POOR_FIT_R2, IdentificationResult

__all__ = [
    "FITTABLE",
    "IdentificationResult",
    "identify",
    "default_bounds",
    "MAX_GRID_POINTS",
    "MAX_STEPS_PER_SIMULATION",
]

_PARAM = {p.name: p for p in CAR_PARAMETERS}
#: Most RK4 steps of one simulation of the fit (a few hundred simulations are run).
MAX_STEPS_PER_SIMULATION = 1_000_000
#: Largest warm-start grid (each point one simulation).
MAX_GRID_POINTS = 4096
#: Largest delay bound by default [s] (beyond every semi-active damper's delay).
DEFAULT_TAU_MAX = 0.1


def default_bounds(name: str, start: float, duration: float) -> tuple[float, float]:
    """Search bounds of a parameter when none are given [its unit].

    ``tau``: ``[0, min(0.1 s, duration / 2)]``; a damping: ``[0, max(5 start,
    5000 N*s/m)]``; a mass or stiffness: ``[start / 5, 5 start]`` (inside the
    parameter's allowed range).
    """
    if name == "tau":
        return 0.0, min(DEFAULT_TAU_MAX, duration / 2.0)
    p = _PARAM[name]
    if not p.positive:
        return max(0.0, p.minimum), min(max(5.0 * start, 5000.0), p.maximum)
    return max(start / 5.0, p.minimum), min(5.0 * start, p.maximum)


def identify(
    record: MeasuredRecord,
    car: QuarterCar,
    fit: Sequence[str] = ("tau", "adjustable_damping"),
    *,
    tau: float | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    noise: Mapping[str, float] | None = None,
    confidence: float = 0.95,
    grid_points: int = 64,
    dt: float | None = None,
    skip: float = 0.0,
    damper=None,
    delay_on: str = "force",
    progress: ProgressCallback | None = None,
) -> IdentificationResult:
    """Fit ``fit`` of the quarter car to ``record`` by least squares (module docstring).

    Parameters
    ----------
    record : MeasuredRecord
        The measurements (:func:`~delaysusp.studies.identify_record.read_record`).
    car : QuarterCar
        The car's parameters [SI]: start values of those fitted, fixed values of the others.
    fit : sequence of str
        Parameters to fit: ``tau`` and :class:`QuarterCar` field names (:data:`FITTABLE`).
    tau : float, optional
        Delay [s]: its start value if fitted (default: the middle of its bounds),
        else its fixed value (then required).
    bounds : mapping of str to (float, float), optional
        Search bounds per fitted parameter [SI]; default :func:`default_bounds`.
        The delay's upper bound must be below half the record's duration.
    noise : mapping of str to float, optional
        Known noise standard deviation per output [its unit]; the others are estimated.
    confidence : float
        Level of the intervals, in (0, 1).
    grid_points : int
        Size of the warm-start grid, 1 .. :data:`MAX_GRID_POINTS`.
    dt : float, optional
        Integration step [s]; rounded down to the record's step over an integer.
        Default: the library's default step (module docstring).
    skip : float
        Lead-in [s] left out of the cost (the simulation still starts at the
        record's first sample, from rest): for a record that does not start at
        rest, long enough for the unknown initial motion to die out (the paper
        car's body mode decays by e in about 0.5 s).
    damper : Damper, optional
        A nonlinear damper model of :mod:`delaysusp.model.dampers` in place of the
        paper's linear delayed damper (``None``), simulated by
        :func:`~delaysusp.simulation.nonlinear.simulate_damper` (about ten times
        slower); its own parameters are held, the car's ``c_r`` (the linear
        family's ``adjustable_damping``, the MR models' controller gain) may be
        fitted. The critical delay is then that of its small-motion
        linearization (:meth:`Damper.linear_damping`), when it has one.
    delay_on : {"force", "command"}
        Where the delay acts in ``damper``.
    progress : callable, optional
        ``progress(done, total)`` after each simulation (``total`` is an estimate).

    Returns
    -------
    IdentificationResult

    Raises
    ------
    ValueError
        An unknown or repeated parameter, ``tau`` neither fitted nor given, a bound outside the parameter's range
        or beyond the record, a start outside its bounds, noise for an output the
        record lacks, a bad level or grid size.
    """
    t0 = time.perf_counter()
    names, tau, starts, bnds, skip, noise = _checked_request(
        record, car, fit, tau, bounds, noise, confidence, grid_points, skip
    )
    sub = _substeps(record, car, names, bnds, damper, delay_on, dt)
    coarse = max(1, math.ceil(sub / 4))
    problem = FitProblem(
        record, car, names, bnds, tau, record.dt / sub, record.dt / coarse, skip, progress,
        damper, delay_on,
    )  # fmt: skip
    d = len(names)
    budget = int(grid_points)
    problem.expected = budget + 1 + 20 * d  # about what the fit and the profiles take
    outputs = problem.outputs
    scale = np.array([float(np.sqrt(np.mean(record.outputs[k] ** 2))) for k in outputs])
    problem.sigma = np.array([noise.get(k, s) for k, s in zip(outputs, scale, strict=True)])

    u_start = problem.u_of(starts)
    u_grid, n_grid = grid_start(problem, u_start, budget)
    grid_best = problem.theta(u_grid)
    free = np.arange(d)
    u_hat, res = fit_subset(problem, u_grid, free, u_grid)
    N = int(problem.mask.sum())
    used = problem.used
    for _ in range(4):  # noise levels and parameters together (module docstring)
        r = (problem.y - problem.predict(u_hat)).reshape(-1)
        sigma_new = problem.sigma.copy()
        pos = 0
        for k, (name, size) in enumerate(zip(outputs, problem.sizes, strict=True)):
            rk = r[pos : pos + size][used]
            pos += size
            if name not in noise and np.all(np.isfinite(rk)):
                dof_k = max(rk.size - d * rk.size / N, 1.0)
                sigma_new[k] = max(float(np.sqrt(rk @ rk / dof_k)), 1e-300)
        change = np.max(np.abs(np.log(sigma_new / problem.sigma)))
        problem.sigma = sigma_new
        if change < 0.01:
            break
        u_hat, res = fit_subset(problem, u_hat, free, u_hat)

    chi2_min = problem.chi2(u_hat)
    J = problem.jacobian(u_hat)
    try:
        cov = np.linalg.pinv(J.T @ J)
    except np.linalg.LinAlgError:  # pragma: no cover - pinv of a finite matrix
        cov = np.full((d, d), np.inf)
    # chi2 quantile with 1 degree of freedom: the square of the normal's two-sided quantile
    # (stdlib; scipy.stats costs a second of import)
    q = NormalDist().inv_cdf(0.5 + 0.5 * confidence) ** 2
    se_u = np.sqrt(np.maximum(np.diag(cov), 0.0))
    intervals, at_bound = {}, {}
    for j, n in enumerate(names):
        ends, flags = [], []
        for direction in (-1, 1):
            v, flag = profile_end(problem, u_hat, j, direction, chi2_min, q, se_u[j], cov)
            ends.append(float(bnds[n][0] + v * problem.span[j]))
            flags.append(flag)
        intervals[n] = (ends[0], ends[1])
        at_bound[n] = (flags[0], flags[1])

    theta_hat = problem.theta(u_hat)
    pred = problem.predict(u_hat)
    fitted, rms, r2 = {}, {}, {}
    pos = 0
    for name, size in zip(outputs, problem.sizes, strict=True):
        yk, pk = record.outputs[name], pred[pos : pos + size]
        pos += size
        fitted[name] = pk
        res_k = (yk - pk)[used]
        rms[name] = float(np.sqrt(np.mean(res_k**2)))
        ss_tot = float(np.sum((yk[used] - np.mean(yk[used])) ** 2))
        r2[name] = 1.0 - float(res_k @ res_k) / ss_tot if ss_tot > 0 else math.nan
    car_hat, tau_hat = problem.car_tau(theta_hat)
    car_lin = _linearized(car_hat, damper, delay_on)
    tau_c = None if car_lin is None else _critical_delay(car_lin, tau_hat)
    window = None if car_lin is None else _stable_window(car_lin, tau_hat)
    margin, margin_iv, open_ends = _margin(
        problem, theta_hat, tau_hat, tau_c, cov, q, at_bound, damper, delay_on
    )
    return IdentificationResult(
        record=record,
        fitted_names=names,
        estimates=theta_hat,
        intervals=intervals,
        at_bound=at_bound,
        bounds=bnds,
        starts=starts,
        standard_errors={n: float(se_u[j] * problem.span[j]) for j, n in enumerate(names)},
        confidence=float(confidence),
        noise={k: float(s) for k, s in zip(outputs, problem.sigma, strict=True)},
        noise_source={k: ("given" if k in noise else "estimated") for k in outputs},
        residual_rms=rms,
        r_squared=r2,
        fitted=fitted,
        car=car_hat,
        tau=tau_hat,
        critical_delay=tau_c,
        margin=margin,
        margin_interval=margin_iv,
        chi2=chi2_min,
        dof=int(N - d),
        simulations=problem.count,
        grid_points=n_grid,
        grid_start=grid_best,
        success=bool(res.success),
        message=str(res.message),
        dt=problem.dt[False],
        elapsed=time.perf_counter() - t0,
        skip=skip,
        margin_open=open_ends,
        stable_window=window,
        damper=None if damper is None else damper_for(damper, car_hat).to_dict(),
        linearized=car_lin is not None,
        warnings=_warnings(r2, res),
    )


def _critical_delay(car: QuarterCar, tau: float) -> float | None:
    """Exact critical delay [s] (first destabilising crossing), ``None`` if stable for every delay."""
    from ..analysis.stability import quarter_car_stability

    # every first crossing delay theta / omega is below 2 pi / omega: 10 s is beyond any car's
    tau_max = max(10.0, 4.0 * tau)
    analysis = quarter_car_stability(car, tau_max)
    return None if analysis.critical_delay is None else float(analysis.critical_delay)


def _stable_window(car: QuarterCar, tau: float) -> tuple[float, float] | None:
    """The stable delay interval [s] that holds ``tau``, or ``None``."""
    from ..analysis.stability import quarter_car_stability

    analysis = quarter_car_stability(car, max(10.0, 4.0 * tau))
    for lo, hi in analysis.stable_delay_intervals:
        if lo <= tau <= hi:
            return float(lo), float(hi)
    return None


def _linearized(car: QuarterCar, damper, delay_on: str) -> QuarterCar | None:
    """The linear quarter car for small motion (the car itself without a damper model)."""
    if damper is None:
        return car
    c = damper_for(damper, car).linear_damping(delay_on)
    return None if c is None else car.with_adjustable_damping(c)


def _checked_request(record, car, fit, tau, bounds, noise, confidence, grid_points, skip):
    """The request of :func:`identify` checked: names, tau, starts, bounds, skip, noise."""
    duration = record.duration
    names = tuple(fit)
    if not names:
        raise ValueError(f"nothing to fit; allowed: {', '.join(FITTABLE)}")
    for n in names:
        if n not in FITTABLE:
            raise ValueError(f"unknown fit parameter {n!r}; allowed: {', '.join(FITTABLE)}")
    if len(set(names)) != len(names):
        raise ValueError(f"a fit parameter is named twice in {', '.join(names)}")
    if not (0.0 < confidence < 1.0):
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    if not (1 <= int(grid_points) <= MAX_GRID_POINTS):
        raise ValueError(f"grid_points must be in 1 .. {MAX_GRID_POINTS}, got {grid_points!r}")
    if tau is None and "tau" not in names:
        raise ValueError("tau is not fitted: give its value")
    tau = None if tau is None else DELAY.check(float(tau))
    starts = {n: (tau if n == "tau" else float(getattr(car, n))) for n in names}
    given = dict(bounds or {})
    extra = sorted(set(given) - set(names))
    if extra:
        raise ValueError(f"bounds given for {extra[0]!r}, which is not fitted")
    bnds: dict[str, tuple[float, float]] = {}
    for n in names:
        lo, hi = given.get(n, default_bounds(n, starts[n] or 0.0, duration))
        lo, hi = float(lo), float(hi)
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError(f"bounds of {n} must be finite with lower < upper, got {lo:g}, {hi:g}")
        p = DELAY if n == "tau" else _PARAM[n]
        if not (p.admits(lo) or (lo == 0 and not p.positive)) or not p.admits(hi):
            raise ValueError(f"bounds of {n} must be {p.range_text}, got [{lo:g}, {hi:g}]")
        if n == "tau" and hi >= duration / 2.0:
            raise ValueError(
                f"the delay bound {hi:g} s is beyond the record: it must be below half the "
                f"record's duration ({duration:g} s), so that the delayed response is in it"
            )
        if starts[n] is None:  # the delay's start: the middle of its bounds (the grid covers them)
            starts[n] = 0.5 * (lo + hi)
        if not lo <= starts[n] <= hi:
            raise ValueError(
                f"start value of {n} ({starts[n]:g}) is outside its bounds [{lo:g}, {hi:g}]; "
                "give a start inside them"
            )
        bnds[n] = (lo, hi)
    skip = float(skip)
    if not (math.isfinite(skip) and skip >= 0):
        raise ValueError(f"skip must be finite and >= 0 [s], got {skip!r}")
    if int(np.sum(record.t >= skip)) < MIN_SAMPLES:
        raise ValueError(
            f"skip {skip:g} s leaves {int(np.sum(record.t >= skip))} samples of the record; at "
            f"least {MIN_SAMPLES} are needed"
        )
    noise = dict(noise or {})
    for k, s in noise.items():
        if k not in record.outputs:
            raise ValueError(
                f"noise given for {k!r}, which is not in the record ({', '.join(record.outputs)})"
            )
        if not (math.isfinite(s) and s > 0):
            raise ValueError(f"noise level of {k} must be finite and > 0, got {s!r}")

    return names, tau, starts, bnds, skip, noise


def _substeps(record, car, names, bnds, damper, delay_on, dt) -> int:
    """RK4 steps per record sample: one step for the whole fit, bounded work."""
    duration = record.duration
    # one step for the whole fit: the default step of the fastest car inside the bounds
    corners = [car] + [
        dataclasses.replace(car, **{n: bnds[n][side] for n in names if n != "tau"})
        for side in (0, 1)
    ]
    h = min(model_step(c, damper, delay_on, duration) for c in corners)
    if dt is not None:
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be finite and > 0 [s], got {dt!r}")
        h = float(dt)
    sub = max(1, math.ceil(record.dt / h - 1e-9))
    steps = (record.samples - 1) * sub
    if steps > MAX_STEPS_PER_SIMULATION:
        raise ValueError(
            f"the fit would take {steps:.3g} RK4 steps per simulation (a step of {h:.3g} s, from "
            f"the fastest mode of the car inside the bounds, over {duration:g} s); at most "
            f"{MAX_STEPS_PER_SIMULATION:.0e}: check the masses, stiffnesses and dampings and "
            "their bounds, or use a shorter record"
        )
    return sub


def _margin(problem, theta_hat, tau_hat, tau_c, cov, q, at_bound, damper, delay_on):
    """``tau* - tau`` [s], its delta-method interval (or None) and the parameters left open."""
    if tau_c is None:
        return None, None, ()
    names = problem.names
    d = len(names)
    margin = tau_c - tau_hat
    # delta method: d margin / d theta, theta = lo + u span
    grad = np.zeros(d)
    for j, n in enumerate(names):
        if n == "tau":
            grad[j] = -1.0
            continue
        step = 1e-4 * max(abs(theta_hat[n]), 1.0)
        vals = []
        for sgn in (1, -1):
            th = dict(theta_hat)
            th[n] = theta_hat[n] + sgn * step
            c2, _ = problem.car_tau(th)
            c2 = _linearized(c2, damper, delay_on)
            vals.append(None if c2 is None else _critical_delay(c2, tau_hat))
        if None not in vals:
            grad[j] = (vals[0] - vals[1]) / (2 * step)
    cov_theta = cov * np.outer(problem.span, problem.span)
    sd = math.sqrt(max(float(grad @ cov_theta @ grad), 0.0))
    z = math.sqrt(q)
    # an interval that reaches a search bound leaves the margin open: no linearised
    # interval stands in for what the data do not determine
    open_ends = tuple(n for j, n in enumerate(names) if grad[j] != 0 and any(at_bound[n]))
    margin_iv = None if open_ends else (margin - z * sd, margin + z * sd)
    return margin, margin_iv, open_ends


def _warnings(r2: Mapping[str, float], res) -> tuple[str, ...]:
    """What makes the result doubtful (:attr:`IdentificationResult.warnings`)."""
    out = []
    poor = [f"{k} R^2 = {v:.3g}" for k, v in r2.items() if not v >= POOR_FIT_R2]
    if poor:
        out.append(
            f"poor fit ({', '.join(poor)}): the fit may have stopped in a side minimum of the "
            "delay's cost (use a finer grid or narrower bounds) or the model does not describe "
            "the record; the intervals assume it does"
        )
    if not res.success:
        out.append(f"the least-squares fit did not converge: {res.message}")
    return tuple(out)
