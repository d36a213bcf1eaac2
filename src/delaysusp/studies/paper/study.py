"""The paper's whole study, recomputed: :func:`run_study` and the :class:`PaperStudy` it returns.

:func:`run_study` runs section 4 of Wang, Luo & Zhang (2023) with the Table 2
car: the exact stability analysis for ``c_r = 800`` and ``1300`` N*s/m
(sections 3.1-3.2), the speed-bump simulations of Fig. 3 / Table 3 and
Fig. 4 / Table 4, the spectrograms and band powers of Figs. 5-7, and what the
paper does not show (root locus in the delay, the ``(c_r, tau)`` stability
chart, the exact frequency response, ISO 2631-1 weighted comfort). The
result types are :mod:`.results`, the comparison with the printed numbers
:mod:`.comparison`; figures, tables and the written report are
:mod:`delaysusp.report`.
"""

from __future__ import annotations

import time
from concurrent.futures import Executor
from dataclasses import dataclass, field

import numpy as np

from ..._util.progress import ProgressCallback
from ...analysis.batched import one_blas_thread
from ...analysis.chart import stability_chart
from ...analysis.locus import root_locus
from ...analysis.response import (
    FrequencyResponse,
    iso8608_weighted_rms,
    quarter_car_frequency_response,
)
from ...analysis.roots import CharacteristicRoots, characteristic_roots
from ...analysis.stability import StabilityAnalysis, quarter_car_stability
from ...model.axes import Axis
from ...model.outputs import OUTPUTS
from ...model.quarter_car import PAPER_TABLE2, QuarterCar, quarter_car_dde
from ...model.roads import KMH, PAPER_FIT_BUMP, PAPER_FIT_DURATION, ISO8608Road, SpeedBump
from ...simulation.simulate import SimulationResult, simulate
from ..vehicle_margins import vehicle_margins
from .checks import (
    CrossingCheck,
    SegmentCheck,
    critical_check,
    crossing_checks,
    segment_checks,
)
from .data import CR_STABLE, CR_UNSTABLE, TABLE3_DELAYS, TABLE4_DELAYS
from .real_damper import real_damper_case
from .results import BumpCase, Comfort, DampingCase, PaperStudy
from .spectra import BAND_EDGES, signal_spectra

__all__ = [
    "TAU_MAX",
    "SEGMENT_CHECK_TAU",
    "BAND_EDGES",
    "COMFORT_ROAD",
    "STUDY_STEPS",
    "run_study",
    "signal_spectra",
]

#: Largest delay analysed [s] (covers Table 3's 1.2 s).
TAU_MAX = 1.5
#: Segments between switches re-counted with the spectral method up to this delay [s].
SEGMENT_CHECK_TAU = 0.3
#: Random road for the stationary comfort figure: ISO 8608 class C at 50 km/h.
COMFORT_ROAD = ISO8608Road(road_class="C", speed_m_s=50.0 * KMH)
#: Number of steps :func:`run_study` reports through ``progress``.
STUDY_STEPS = 14


class _Steps:
    """Times each step of the study (``seconds`` by label) and reports it to ``progress``."""

    def __init__(self, progress: ProgressCallback | None) -> None:
        self.seconds: dict[str, float] = {}
        self._progress = progress
        self._done = 0
        self._clock = time.perf_counter()
        if progress is not None:
            progress(0, STUDY_STEPS)

    def __call__(self, label: str) -> None:
        now = time.perf_counter()
        self.seconds[label] = now - self._clock
        self._clock = now
        self._done += 1
        if self._progress is not None:
            self._progress(self._done, STUDY_STEPS)


@dataclass
class _Damping:
    """A :class:`DampingCase` while the study fills it in, step by step."""

    cr: float
    car: QuarterCar
    delays: tuple[float, ...]
    stability: StabilityAnalysis | None = None
    segment_checks: list[SegmentCheck] = field(default_factory=list)
    crossing_checks: list[CrossingCheck] = field(default_factory=list)
    simulations: list[SimulationResult] = field(default_factory=list)
    rightmost: list[CharacteristicRoots] = field(default_factory=list)
    bump_aw: list[float] = field(default_factory=list)
    comfort: list[Comfort] = field(default_factory=list)
    responses: list[FrequencyResponse] = field(default_factory=list)

    def stable_at(self, tau: float) -> bool:
        return self.stability.is_stable_at(tau)

    def freeze(self) -> DampingCase:
        cases = tuple(
            BumpCase(self.cr, tau, self.stable_at(tau), sim, roots, comfort)
            for tau, sim, roots, comfort in zip(
                self.delays, self.simulations, self.rightmost, self.comfort, strict=True
            )
        )
        return DampingCase(
            self.cr,
            self.car,
            self.stability,
            tuple(self.segment_checks),
            tuple(self.crossing_checks),
            cases,
            tuple(self.responses),
        )


def run_study(
    car: QuarterCar = PAPER_TABLE2,
    *,
    road: SpeedBump = PAPER_FIT_BUMP,
    duration: float = PAPER_FIT_DURATION,
    progress: ProgressCallback | None = None,
    executor: Executor | None = None,
) -> PaperStudy:
    """Run the paper's section 4 study and what we add.

    Parameters
    ----------
    car : QuarterCar
        Car [SI]; its ``adjustable_damping`` is replaced by 800 and 1300 N*s/m.
        Default: Table 2.
    road : SpeedBump
        Bump at 10 km/h; default the one fitted to Tables 3-4 (h = 0.0457 m,
        L = 0.3 m, the paper prints neither).
    duration : float
        Simulated time and RMS window [s]; default 10 (fitted, not printed).
    progress : callable, optional
        ``progress(done, total)`` after each of :data:`STUDY_STEPS` steps.
    executor : concurrent.futures.Executor, optional
        Runs :func:`signal_spectra` (and its 0.5-1.1 s import of ``scipy.signal``)
        beside the rest of the study, e.g. the helper process of
        :func:`delaysusp.report.worker.report_worker`; the results are the same.

    Returns
    -------
    PaperStudy

    Notes
    -----
    BLAS runs on one thread during the study: its eigenvalue problems are
    small (order < 200), where extra BLAS threads only contend for the cores
    (10-100 times slower on a busy 2-core machine).
    """
    with one_blas_thread():
        return _run_study(car, road, float(duration), progress, executor)


def _run_study(car, road, duration, progress, executor) -> PaperStudy:
    step = _Steps(progress)
    stable = _Damping(CR_STABLE, car.with_adjustable_damping(CR_STABLE), TABLE3_DELAYS)
    unstable = _Damping(CR_UNSTABLE, car.with_adjustable_damping(CR_UNSTABLE), TABLE4_DELAYS)
    dampings = (stable, unstable)

    for d in dampings:  # 1-2: stability, sections 3.1-3.2
        d.stability = quarter_car_stability(d.car, TAU_MAX)
        d.segment_checks = segment_checks(d.car, d.stability, SEGMENT_CHECK_TAU)
        d.crossing_checks = crossing_checks(d.car, d.stability)
        step(f"stability c_r={d.cr:g}")
    critical = critical_check(unstable.car, float(unstable.stability.critical_delay))

    for d in dampings:  # 3-4: Fig. 3 / Table 3 and Fig. 4 / Table 4
        dde = quarter_car_dde(d.car)
        for tau in d.delays:
            d.simulations.append(simulate(d.car, tau, road, duration))
            d.rightmost.append(characteristic_roots(dde, tau, count=3))
        step(f"simulations c_r={d.cr:g}")

    # 5: Figs. 5-7 near the critical delay; in the helper process if there is one, while
    # the root locus and the charts are computed here
    records = _records(unstable)
    pending = executor.submit(signal_spectra, records) if executor is not None else None
    spectra = signal_spectra(records) if pending is None else None
    step("spectrograms")

    locus = root_locus(quarter_car_dde(unstable.car), np.linspace(0.0, 0.3, 151), count=4)
    step("root locus")

    # 7-8: (c_r, tau) charts with the paper's operating points
    cr_axis = Axis("cr", "adjustable_damping", 0.0, 3000.0, 151)
    wide = stability_chart(cr_axis, Axis("tau", "tau", 0.0, 1.3, 521), car)
    step("chart wide")
    zoom = stability_chart(cr_axis, Axis("tau", "tau", 0.0, 0.1, 401), car)
    step("chart zoom")

    f = np.geomspace(0.1, 100.0, 2500)  # fine: ripples every 1/tau Hz for long delays
    for d in dampings:  # 9: exact frequency response at the paper's delays
        d.responses = [quarter_car_frequency_response(d.car, tau, f) for tau in d.delays]
    step("frequency response")

    # 10-11: ISO 2631-1 comfort
    for d in dampings:
        # the simulation's own a_w (compiled FOH filter): the analogue reference (lsim) agrees
        # to 1e-9 here and took 1.2 s (signals/comfort.py, tests/test_comfort.py)
        d.bump_aw = [r.weighted_rms for r in d.simulations]
    step("comfort over the bump")
    for d in dampings:
        for tau, r, aw in zip(d.delays, d.simulations, d.bump_aw, strict=True):
            random_aw = iso8608_weighted_rms(d.car, tau, COMFORT_ROAD) if d.stable_at(tau) else None
            d.comfort.append(Comfort(r.rms["body_acceleration"], aw, random_aw))
    step("comfort on ISO 8608 road")
    margins = vehicle_margins(CR_UNSTABLE)  # 12: the same damper on the half and full car
    step("half car and full car")
    real = real_damper_case(unstable.car)  # 13: tau = 0.026 s with a force-limited damper
    step("real damper limit cycle")
    if pending is not None:
        try:
            spectra = pending.result()
        except Exception:  # the helper died (or failed): the same work here
            spectra = signal_spectra(records)
    step("done")
    return PaperStudy(
        car=car,
        road=road,
        duration=duration,
        cr_stable=stable.freeze(),
        cr_unstable=unstable.freeze(),
        critical_check=critical,
        spectra=spectra,
        locus=locus,
        chart_wide=wide,
        chart_zoom=zoom,
        comfort_road=COMFORT_ROAD,
        segment_check_tau=SEGMENT_CHECK_TAU,
        vehicle_margins=margins,
        real_damper=real,
        seconds=step.seconds,
    )


def _records(d: _Damping) -> list[tuple[float, float, dict[str, np.ndarray]]]:
    """``(tau, dt, {output name: samples})`` of each simulation of ``d``: what the spectra need."""
    return [
        (tau, r.dt, {q.name: r.signals[q.name] for q in OUTPUTS})
        for tau, r in zip(d.delays, d.simulations, strict=True)
    ]
