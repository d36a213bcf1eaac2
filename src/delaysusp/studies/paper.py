"""The paper's whole study, recomputed, with every printed number beside ours.

:func:`run_study` runs section 4 of Wang, Luo & Zhang (2023) [1]_ with the
Table 2 car and returns a :class:`PaperStudy`: the exact stability analysis
for ``c_r = 800`` and ``1300`` N*s/m (sections 3.1-3.2), the speed-bump
simulations of Fig. 3 / Table 3 and Fig. 4 / Table 4, the spectrograms and
band powers of Figs. 5-7, and what the paper does not show (root locus in the
delay, the ``(c_r, tau)`` stability chart, the exact frequency response, ISO
2631-1 weighted comfort). :func:`compare_with_paper` puts every number the
paper prints (:data:`PAPER_PRINTED`) beside ours, with the relative
difference, the reason for a difference and how ours is checked by an
independent method. The core never imports matplotlib: figures and HTML are
made by :mod:`delaysusp.report.figures` and :mod:`delaysusp.report.html`.

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
   DOI 10.20104/j.cnki.1674-6546.20230269
"""

from __future__ import annotations

import csv
import io
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from decimal import Decimal

import numpy as np

from .. import __version__
from ..analysis.chart import StabilityChart, stability_chart
from ..analysis.locus import RootLocus, root_locus
from ..analysis.response import (
    FrequencyResponse,
    iso8608_weighted_rms,
    quarter_car_frequency_response,
)
from ..analysis.roots import CharacteristicRoots, characteristic_roots, count_unstable_roots
from ..analysis.stability import StabilityAnalysis, quarter_car_stability
from ..model.axes import Axis
from ..model.outputs import OUTPUT_NAMES
from ..model.quarter_car import PAPER_TABLE2, QuarterCar, quarter_car_dde
from ..model.roads import KMH, PAPER_FIT_BUMP, PAPER_FIT_DURATION, ISO8608Road, SpeedBump
from ..signals.comfort import weighted_rms
from ..signals.timefreq import BandPower, Spectrogram, band_power, spectrogram
from ..simulation.simulate import SimulationResult, simulate

__all__ = [
    "PAPER_PRINTED",
    "PAPER_CROSSING_OMEGA",
    "PAPER_COS_THETA",
    "PAPER_SIN_THETA_SIGN",
    "PAPER_CRITICAL_DELAY",
    "PAPER_TABLE3",
    "PAPER_TABLE4",
    "PAPER_TABLE4_GROWTH",
    "TABLE3_DELAYS",
    "TABLE4_DELAYS",
    "STUDY_STEPS",
    "Column",
    "Table",
    "SegmentCheck",
    "CrossingCheck",
    "ComparisonRow",
    "Claim",
    "PaperStudy",
    "run_study",
    "compare_with_paper",
    "paper_claims",
    "report_tables",
]

# ---------------------------------------------------------------------------
# What the paper prints, as printed (strings keep the printed digits)
# ---------------------------------------------------------------------------

#: Crossing frequencies [rad/s], section 4 text before eq. (35); the paper numbers them ascending.
PAPER_CROSSING_OMEGA = ("7.4156", "9.3384", "74.1631", "95.38042")
#: ``cos theta_i`` printed in eq. (35)-(38), the same at all four crossings.
PAPER_COS_THETA = "-0.7192"
#: Sign of ``sin theta_i`` in eq. (35)-(38), in the order of :data:`PAPER_CROSSING_OMEGA`.
PAPER_SIN_THETA_SIGN = (-1, +1, -1, +1)
#: Critical delay [s], section 4 after eq. (38) and conclusion a; stability interval 0-0.025 s.
PAPER_CRITICAL_DELAY = "0.025"
#: Delays [s] of Table 3 (c_r = 800 N*s/m) and Table 4 (c_r = 1300 N*s/m).
TABLE3_DELAYS = (0.0, 0.4, 0.8, 1.2)
TABLE4_DELAYS = (0.024, 0.025, 0.026)
#: Table 3: RMS body acceleration [m/s^2], suspension travel [m], dynamic tire load [N].
PAPER_TABLE3 = {
    0.0: ("0.7554", "0.0036", "381.3165"),
    0.4: ("0.7260", "0.0061", "588.0177"),
    0.8: ("0.6731", "0.0046", "587.2757"),
    1.2: ("0.6896", "0.0053", "587.3433"),
}
#: Table 4: RMS as in Table 3, c_r = 1300 N*s/m.
PAPER_TABLE4 = {
    0.024: ("1.0021", "0.0038", "503.2406"),
    0.025: ("1.3084", "0.0047", "841.0821"),
    0.026: ("9.3393", "0.0317", "7747.000"),
}
#: Table 4 growth rows ("增幅/%") [%] relative to tau = 0.024 s.
PAPER_TABLE4_GROWTH = {
    0.025: ("30.57", "23.68", "67.13"),
    0.026: ("831.97", "734.21", "1439.42"),
}
#: Every printed number, by where it is printed.
PAPER_PRINTED = {
    "crossing_omega_rad_s": PAPER_CROSSING_OMEGA,
    "cos_theta": PAPER_COS_THETA,
    "sin_theta_sign": PAPER_SIN_THETA_SIGN,
    "critical_delay_s": PAPER_CRITICAL_DELAY,
    "stable_delay_interval_s": ("0", PAPER_CRITICAL_DELAY),
    "table3_rms": PAPER_TABLE3,
    "table4_rms": PAPER_TABLE4,
    "table4_growth_percent": PAPER_TABLE4_GROWTH,
}

#: Adjustable dampings of section 4 [N*s/m]: delay-independent case and unstable case.
CR_STABLE, CR_UNSTABLE = 800.0, 1300.0
#: Largest delay analysed [s] (covers Table 3's 1.2 s).
TAU_MAX = 1.5
#: Segments between switches re-counted with the spectral method up to this delay [s].
SEGMENT_CHECK_TAU = 0.3
#: Frequency bands [Hz] for Figs. 5-7 (the paper's 0-20 Hz first); the last ends at Nyquist.
BAND_EDGES = (0.0, 20.0, 40.0, 100.0)
#: Random road for the stationary comfort figure: ISO 8608 class and speed [km/h].
COMFORT_ROAD_CLASS, COMFORT_SPEED_KMH = "C", 50.0

SIGNAL_TITLES = {
    "body_acceleration": "body acceleration",
    "suspension_travel": "suspension travel",
    "tire_load": "dynamic tire load",
}
SIGNAL_UNITS = {"body_acceleration": "m/s²", "suspension_travel": "m", "tire_load": "N"}
#: Paper figure of each signal's spectrogram.
SPECTROGRAM_FIGURE = {"body_acceleration": 5, "suspension_travel": 6, "tire_load": 7}


def _value(text: str) -> float:
    return float(text)


def _half_ulp(text: str) -> float:
    """Half a unit in the last printed digit of ``text`` (the rounding of a printed number)."""
    exp = Decimal(text).as_tuple().exponent
    return 0.5 * 10.0 ** int(exp)


# ---------------------------------------------------------------------------
# Tables shared by the HTML, markdown and CSV outputs
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Column:
    """A table column: header with unit in brackets, CSV key and display format."""

    header: str
    key: str
    fmt: str = ""

    def show(self, value) -> str:
        """Display text of one cell (``—`` for ``None``)."""
        if value is None:
            return "—"
        if isinstance(value, float):
            if math.isnan(value):
                return "—"
            if math.isinf(value):
                return "∞"
            return format(value, self.fmt) if self.fmt else f"{value:.6g}"
        return str(value)


def _csv_cell(v):
    """CSV text of one value: floats (NumPy's too) at full precision, ints as ints, rest as text."""
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)


@dataclass(frozen=True)
class Table:
    """A titled table, written as CSV (full precision) and shown in the report (rounded)."""

    name: str
    title: str
    columns: list[Column]
    rows: list[list]
    note: str = ""

    def to_csv(self) -> str:
        """CSV text with the column keys (units in the names) as header."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow([c.key for c in self.columns])
        for row in self.rows:
            w.writerow([_csv_cell(v) for v in row])
        return buf.getvalue()

    def shown(self) -> list[list[str]]:
        """Rows as display strings."""
        return [[c.show(v) for c, v in zip(self.columns, row, strict=True)] for row in self.rows]

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "title": self.title,
            "columns": [c.key for c in self.columns],
            "rows": [list(r) for r in self.rows],
        }


# ---------------------------------------------------------------------------
# Results
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class SegmentCheck:
    """Root count between two stability switches, analytic vs spectral (independent).

    Attributes
    ----------
    lo, hi : float
        Segment of delays [s] between consecutive switches.
    tau : float
        Midpoint where both counts are taken [s].
    analytic, spectral : int
        Roots with ``Re s > 0`` from the crossing analysis and from Chebyshev
        collocation of the DDE (:func:`~delaysusp.analysis.roots.count_unstable_roots`).
    """

    lo: float
    hi: float
    tau: float
    analytic: int
    spectral: int

    @property
    def agree(self) -> bool:
        return self.analytic == self.spectral

    def to_dict(self) -> dict:
        return {
            "lo_s": self.lo,
            "hi_s": self.hi,
            "tau_s": self.tau,
            "analytic": self.analytic,
            "spectral": self.spectral,
            "agree": self.agree,
        }


@dataclass(frozen=True)
class CrossingCheck:
    """Spectral root nearest ``i omega_i`` at the first crossing delay ``tau_{i,0}``.

    Attributes
    ----------
    omega : float
        Crossing frequency from ``F(omega) = 0`` [rad/s].
    tau : float
        ``tau_{i,0}`` [s].
    root : complex
        Nearest characteristic root from the spectral method [1/s]; ``Re`` ~ 0
        and ``Im`` ~ ``omega`` confirm the crossing independently.
    """

    omega: float
    tau: float
    root: complex

    def to_dict(self) -> dict:
        return {
            "omega": self.omega,
            "tau_s": self.tau,
            "root_re": self.root.real,
            "root_im": self.root.imag,
        }


@dataclass(frozen=True)
class ComparisonRow:
    """One printed number of the paper beside ours.

    Attributes
    ----------
    quantity : str
        What it is and where it is printed.
    unit : str
    paper, ours : float or str
        Paper's value as printed (str) and ours (float, or text for signs and intervals).
    rel_diff : float or None
        ``(ours - paper) / |paper|`` [-], ``None`` when not numeric.
    status : str
        ``"agrees"`` (within the printed rounding), ``"close"`` (< 3 %), ``"differs"``.
    reason : str
        One line: why they differ (or ``""`` when they agree).
    proof : str
        How our value is checked independently.
    """

    quantity: str
    unit: str
    paper: str
    ours: float | str
    rel_diff: float | None
    status: str
    reason: str
    proof: str

    def to_dict(self) -> dict:
        return {
            "quantity": self.quantity,
            "unit": self.unit,
            "paper": self.paper,
            "ours": self.ours,
            "rel_diff": self.rel_diff,
            "status": self.status,
            "reason": self.reason,
            "proof": self.proof,
        }


@dataclass(frozen=True)
class Claim:
    """A finding the paper states in words, and what our numbers say."""

    where: str
    paper: str
    ours: str
    holds: bool

    def to_dict(self) -> dict:
        return {"where": self.where, "paper": self.paper, "ours": self.ours, "holds": self.holds}


@dataclass(eq=False)
class PaperStudy:
    """Everything :func:`run_study` computed.

    Attributes
    ----------
    car : QuarterCar
        Table 2 car (its ``adjustable_damping`` is replaced per case).
    road : SpeedBump
        Bump of the simulations (fitted, :data:`~delaysusp.model.roads.PAPER_FIT_BUMP`).
    duration : float
        Simulated time and RMS window [s].
    stability : dict of float to StabilityAnalysis
        Per ``c_r`` [N*s/m], delays ``[0, TAU_MAX]``.
    segment_checks : dict of float to list of SegmentCheck
    crossing_checks : dict of float to list of CrossingCheck
    critical_checks : dict
        Spectral root counts just before and after the critical delay of ``c_r = 1300``.
    simulations : dict of (float, float) to SimulationResult
        Keyed ``(c_r, tau)``, with series.
    rightmost : dict of (float, float) to CharacteristicRoots
        Rightmost roots at each simulated case (decay or growth rate).
    spectrograms : dict of (str, float) to Spectrogram
        ``(signal, tau)`` for ``c_r = 1300`` (Figs. 5-7).
    band_powers : dict of (str, float) to BandPower
    locus : RootLocus
        ``c_r = 1300``, ``tau`` in [0, 0.3] s.
    charts : dict of str to StabilityChart
        ``"wide"`` (tau up to 1.3 s) and ``"zoom"`` (tau up to 0.1 s).
    responses : dict of float to list of FrequencyResponse
        Exact frequency response per ``c_r`` at its paper delays.
    comfort : dict of (float, float) to dict
        ISO 2631-1 W_k weighted RMS body acceleration [m/s^2] over the bump
        (``"bump_aw"``) and on a stationary ISO 8608 road (``"random_aw"``).
    seconds : dict of str to float
        Wall time per step [s].
    """

    car: QuarterCar
    road: SpeedBump
    duration: float
    stability: dict[float, StabilityAnalysis] = field(default_factory=dict)
    segment_checks: dict[float, list[SegmentCheck]] = field(default_factory=dict)
    crossing_checks: dict[float, list[CrossingCheck]] = field(default_factory=dict)
    critical_checks: dict = field(default_factory=dict)
    simulations: dict[tuple[float, float], SimulationResult] = field(default_factory=dict)
    rightmost: dict[tuple[float, float], CharacteristicRoots] = field(default_factory=dict)
    spectrograms: dict[tuple[str, float], Spectrogram] = field(default_factory=dict)
    band_powers: dict[tuple[str, float], BandPower] = field(default_factory=dict)
    locus: RootLocus | None = None
    charts: dict[str, StabilityChart] = field(default_factory=dict)
    responses: dict[float, list[FrequencyResponse]] = field(default_factory=dict)
    comfort: dict[tuple[float, float], dict] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)

    # -- derived -------------------------------------------------------------
    def case_car(self, cr: float) -> QuarterCar:
        """The Table 2 car with ``c_r`` [N*s/m]."""
        return self.car.with_adjustable_damping(cr)

    @property
    def cases(self) -> list[tuple[float, float]]:
        """``(c_r, tau)`` of Tables 3 and 4."""
        return [(CR_STABLE, t) for t in TABLE3_DELAYS] + [(CR_UNSTABLE, t) for t in TABLE4_DELAYS]

    @property
    def critical_delay(self) -> float:
        """Critical delay of ``c_r = 1300`` [s]."""
        return float(self.stability[CR_UNSTABLE].critical_delay)

    @property
    def crossings_hz(self) -> list[float]:
        """Crossing frequencies ``omega_i / 2 pi`` of ``c_r = 1300`` [Hz]."""
        return [c.frequency_hz for c in self.stability[CR_UNSTABLE].crossings]

    def growth(self, tau: float, name: str) -> float:
        """Table 4 growth [%] of RMS ``name`` at ``tau`` relative to tau = 0.024 s."""
        base = self.simulations[(CR_UNSTABLE, TABLE4_DELAYS[0])].rms[name]
        return 100.0 * (self.simulations[(CR_UNSTABLE, tau)].rms[name] / base - 1.0)

    def to_dict(self) -> dict:
        """All numbers, JSON-ready (no series)."""

        def key(cr, tau):
            return f"cr={cr:g},tau={tau:g}"

        return {
            "model": self.car.to_dict(),
            "road": self.road.to_dict(),
            "duration_s": self.duration,
            "stability": {
                f"cr={cr:g}": {
                    **a.to_dict(),
                    "segment_checks": [c.to_dict() for c in self.segment_checks.get(cr, [])],
                    "crossing_checks": [c.to_dict() for c in self.crossing_checks.get(cr, [])],
                }
                for cr, a in self.stability.items()
            },
            "critical_checks": self.critical_checks,
            "simulations": {
                key(cr, tau): {
                    **r.to_dict(),
                    "rightmost_root": _root_dict(self.rightmost.get((cr, tau))),
                    "comfort": self.comfort.get((cr, tau), {}),
                }
                for (cr, tau), r in self.simulations.items()
            },
            "table4_growth_percent": {
                f"tau={tau:g}": {n: self.growth(tau, n) for n in OUTPUT_NAMES}
                for tau in TABLE4_DELAYS[1:]
            },
            "band_power": {
                f"{name},tau={tau:g}": {
                    **bp.to_dict(),
                    "spectrogram": self.spectrograms[(name, tau)].to_dict(),
                }
                for (name, tau), bp in self.band_powers.items()
            },
            "root_locus": {
                "cr": CR_UNSTABLE,
                "tau_s": self.locus.taus.tolist() if self.locus else [],
                "spectral_abscissa": self.locus.spectral_abscissa.tolist() if self.locus else [],
                "sign_changes_s": self.locus.sign_changes().tolist() if self.locus else [],
            },
            "charts": {k: c.to_dict() for k, c in self.charts.items()},
            "frequency_response_peaks": {
                f"cr={cr:g},tau={fr.tau:g}": {
                    "stable": fr.stable,
                    **{
                        name: {
                            "peak_gain": float(np.max(fr.gain(name))),
                            "at_hz": float(fr.frequencies_hz[np.argmax(fr.gain(name))]),
                        }
                        for name in OUTPUT_NAMES
                    },
                }
                for cr, frs in self.responses.items()
                for fr in frs
            },
            "seconds": dict(self.seconds),
        }


def _root_dict(r: CharacteristicRoots | None) -> dict | None:
    if r is None or not len(r.roots):
        return None
    s = r.roots[0]
    return {"re": float(s.real), "im": float(s.imag), "frequency_hz": float(s.imag / (2 * math.pi))}


# ---------------------------------------------------------------------------
# The study
# ---------------------------------------------------------------------------

#: Number of steps :func:`run_study` reports through ``on_step`` (for a progress bar).
STUDY_STEPS = 12


def _segment_checks(car: QuarterCar, a: StabilityAnalysis, upto: float) -> list[SegmentCheck]:
    edges = [0.0] + [sw.tau for sw in a.switches if sw.tau <= upto]
    edges = sorted(set(edges)) + [min(upto, a.tau_max)]
    dde = quarter_car_dde(car)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        if hi <= lo:
            continue
        mid = 0.5 * (lo + hi)
        out.append(
            SegmentCheck(lo, hi, mid, a.unstable_roots_at(mid), count_unstable_roots(dde, mid))
        )
    return out


def _crossing_checks(car: QuarterCar, a: StabilityAnalysis) -> list[CrossingCheck]:
    dde = quarter_car_dde(car)
    out = []
    for c in a.crossings:
        if not c.delays:
            continue
        r = characteristic_roots(dde, c.delays[0], count=8)
        nearest = r.roots[np.argmin(np.abs(r.roots - 1j * c.omega))]
        out.append(CrossingCheck(c.omega, c.delays[0], complex(nearest)))
    return out


def _random_road_aw(car: QuarterCar, tau: float, stable: bool) -> float | None:
    """W_k weighted RMS [m/s^2] on a stationary ISO 8608 road (``None`` where unstable).

    :func:`~delaysusp.analysis.response.iso8608_weighted_rms` integrates the exact response
    on a dense grid that resolves the sharp wheel-mode peak next to tau*.
    """
    if not stable:
        return None
    road = ISO8608Road(road_class=COMFORT_ROAD_CLASS, speed_m_s=COMFORT_SPEED_KMH * KMH)
    return iso8608_weighted_rms(car, tau, road)


def run_study(
    car: QuarterCar = PAPER_TABLE2,
    *,
    road: SpeedBump = PAPER_FIT_BUMP,
    duration: float = PAPER_FIT_DURATION,
    on_step: Callable[[str], None] | None = None,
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
    on_step : callable, optional
        Called with a label after each of :data:`STUDY_STEPS` steps.

    Returns
    -------
    PaperStudy

    Notes
    -----
    BLAS runs on one thread during the study: its eigenvalue problems are
    small (order < 200), where extra BLAS threads only contend for the cores
    (10-100 times slower on a busy 2-core machine).
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        return _run_study(car, road, duration, on_step)


def _run_study(car, road, duration, on_step) -> PaperStudy:
    study = PaperStudy(car=car, road=road, duration=float(duration))
    clock = time.perf_counter()

    def step(label: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        study.seconds[label] = now - clock
        clock = now
        if on_step is not None:
            on_step(label)

    # 1-2: stability, sections 3.1-3.2
    for cr in (CR_STABLE, CR_UNSTABLE):
        c = study.case_car(cr)
        a = quarter_car_stability(c, TAU_MAX)
        study.stability[cr] = a
        study.segment_checks[cr] = _segment_checks(c, a, SEGMENT_CHECK_TAU)
        study.crossing_checks[cr] = _crossing_checks(c, a)
        step(f"stability c_r={cr:g}")
    dde = quarter_car_dde(study.case_car(CR_UNSTABLE))
    tc = study.critical_delay
    study.critical_checks = {
        "tau_s": tc,
        "spectral_unstable_roots_before": count_unstable_roots(dde, tc - 1e-4),
        "spectral_unstable_roots_after": count_unstable_roots(dde, tc + 1e-4),
        "offset_s": 1e-4,
    }

    # 3-4: Fig. 3 / Table 3 and Fig. 4 / Table 4
    for cr, taus in ((CR_STABLE, TABLE3_DELAYS), (CR_UNSTABLE, TABLE4_DELAYS)):
        c = study.case_car(cr)
        d = quarter_car_dde(c)
        for tau in taus:
            r = simulate(c, tau, road, duration)
            study.simulations[(cr, tau)] = r
            study.rightmost[(cr, tau)] = characteristic_roots(d, tau, count=3)
        step(f"simulations c_r={cr:g}")

    # 5: Figs. 5-7, spectrograms and band power near the critical delay
    for tau in TABLE4_DELAYS:
        r = study.simulations[(CR_UNSTABLE, tau)]
        fs = 1.0 / r.dt
        bands = [(lo, hi) for lo, hi in zip(BAND_EDGES[:-1], BAND_EDGES[1:], strict=True)]
        bands.append((BAND_EDGES[-1], fs / 2))
        for name in OUTPUT_NAMES:
            spec = spectrogram(r.signals[name], fs)
            study.spectrograms[(name, tau)] = spec
            study.band_powers[(name, tau)] = band_power(spec, bands)
    step("spectrograms")

    # 6: root locus in tau, c_r = 1300
    study.locus = root_locus(dde, np.linspace(0.0, 0.3, 151), count=4)
    step("root locus")

    # 7-8: (c_r, tau) charts with the paper's operating points
    cr_axis = Axis("cr", "adjustable_damping", 0.0, 3000.0, 151)
    study.charts["wide"] = stability_chart(cr_axis, Axis("tau", "tau", 0.0, 1.3, 521), car)
    step("chart wide")
    study.charts["zoom"] = stability_chart(cr_axis, Axis("tau", "tau", 0.0, 0.1, 401), car)
    step("chart zoom")

    # 9: exact frequency response at the paper's delays
    f = np.geomspace(0.1, 100.0, 2500)  # fine: ripples every 1/tau Hz for long delays
    for cr, taus in ((CR_STABLE, TABLE3_DELAYS), (CR_UNSTABLE, TABLE4_DELAYS)):
        c = study.case_car(cr)
        study.responses[cr] = [quarter_car_frequency_response(c, tau, f) for tau in taus]
    step("frequency response")

    # 10-11: ISO 2631-1 comfort
    for cr, tau in study.cases:
        r = study.simulations[(cr, tau)]
        study.comfort[(cr, tau)] = {
            "bump_aw_m_s2": weighted_rms(r.signals["body_acceleration"], r.dt),
            "bump_rms_m_s2": r.rms["body_acceleration"],
        }
    step("comfort over the bump")
    for cr, tau in study.cases:
        study.comfort[(cr, tau)]["random_aw_m_s2"] = _random_road_aw(
            study.case_car(cr), tau, study.stability[cr].is_stable_at(tau)
        )
    step("comfort on ISO 8608 road")
    step("done")
    return study


# ---------------------------------------------------------------------------
# Paper vs computed
# ---------------------------------------------------------------------------

_FIT = (
    "unstated parameters: bump h, L and RMS window not printed "
    "(fitted: 0.0457 m, 0.3 m, 10 s; one scale h for all 21 cells)"
)
_SIM_PROOF = "RK4 delay integrator vs independent solve_ivp method of steps (tests)"


def _row(quantity, unit, paper: str, ours: float, reason_if_differs: str, proof: str):
    p = _value(paper)
    rel = (ours - p) / abs(p) if p != 0 else None
    if abs(ours - p) <= _half_ulp(paper) * (1 + 1e-9):
        status, reason = "agrees", "rounding only: ours rounds to the printed value"
    elif rel is not None and abs(rel) < 0.03:
        status, reason = "close", reason_if_differs
    else:
        status, reason = "differs", reason_if_differs
    return ComparisonRow(quantity, unit, paper, ours, rel, status, reason, proof)


def compare_with_paper(study: PaperStudy) -> list[ComparisonRow]:
    """Every number the paper prints beside ours (:data:`PAPER_PRINTED`)."""
    rows: list[ComparisonRow] = []
    a = study.stability[CR_UNSTABLE]
    by_omega = sorted(a.crossings, key=lambda c: c.omega)  # the paper numbers them ascending
    checks = {c.omega: c for c in study.crossing_checks[CR_UNSTABLE]}
    for i, (text, c) in enumerate(zip(PAPER_CROSSING_OMEGA, by_omega, strict=True), start=1):
        chk = checks.get(c.omega)
        proof = "positive root of F(ω) = |P(iω)|² − |Q(iω)|² (eq. 22) by exact real-root isolation"
        if chk is not None:
            proof += (
                f"; spectral method at τ = {chk.tau:.6f} s finds the root "
                f"{chk.root.real:+.1e} + {chk.root.imag:.4f}i"
            )
        rows.append(
            _row(
                f"crossing frequency ω{i} (section 4, c_r = 1300)",
                "rad/s",
                text,
                c.omega,
                "rounding in the paper's root solver (last two printed digits; docs/paper-notes.md)",
                proof,
            )
        )
    for i, c in enumerate(by_omega, start=1):
        rows.append(
            _row(
                f"cos θ{i} (eq. {34 + i}, ω{i} = {c.omega:.4f} rad/s)",
                "-",
                PAPER_COS_THETA,
                c.cos_theta,
                "misprint: −0.7192 for −0.7692 = −c2/c_r (eq. 23 with Q_R = 0; docs/paper-notes.md)",
                "closed form cos θ = −c2/c_r = −1000/1300 equals eq. (23) evaluated from P, Q",
            )
        )
    for i, (sign, c) in enumerate(zip(PAPER_SIN_THETA_SIGN, by_omega, strict=True), start=1):
        ours_sign = 1 if c.sin_theta > 0 else -1
        rows.append(
            ComparisonRow(
                f"sign of sin θ{i} (eq. {34 + i})",
                "-",
                "> 0" if sign > 0 else "< 0",
                f"{c.sin_theta:+.4f}",
                None,
                "agrees" if ours_sign == sign else "differs",
                "" if ours_sign == sign else "sign differs",
                "eq. (23); θ = atan2(sin θ, cos θ) in [0, 2π)",
            )
        )
    cc = study.critical_checks
    tc = study.critical_delay
    crit_proof = (
        f"spectral root count {cc['spectral_unstable_roots_before']} at τ* − 0.1 ms and "
        f"{cc['spectral_unstable_roots_after']} at τ* + 0.1 ms"
    )
    if study.locus is not None:
        sc = study.locus.sign_changes()
        if sc.size:
            crit_proof += f"; root locus abscissa changes sign at {sc[0]:.5f} s"
    rounding = (
        "rounding: the paper gives τ* to 1 ms (0.025 s stable, 0.026 s unstable, as here); "
        "0.025 s is 0.67 ms below the true τ*"
    )
    rows.append(
        _row(
            "critical delay τ* (section 4, conclusion a)",
            "s",
            PAPER_CRITICAL_DELAY,
            tc,
            rounding,
            crit_proof,
        )
    )
    windows = a.stable_delay_intervals
    later = " ∪ ".join(f"({lo:.6f}, {hi:.6f})" for lo, hi in windows[1:])
    rows.append(
        ComparisonRow(
            "stable delay interval (section 4)",
            "s",
            "0 – 0.025",
            f"[0, {tc:.6f})" + (f" ∪ {later}" if later else ""),
            (tc - 0.025) / 0.025,
            "differs",
            "rounding of τ*; the paper stops at the first switch and misses "
            f"{len(windows) - 1} later stable windows",
            "every segment between switches up to 0.3 s re-counted by the spectral method "
            "(table of stable windows)",
        )
    )
    di = study.stability[CR_UNSTABLE].delay_independent_gain
    rows.append(
        ComparisonRow(
            "c_r stable for every delay (section 3.1)",
            "N·s/m",
            "not printed (conditions only)",
            " ∪ ".join(str(iv) for iv in di) if di else "none",
            None,
            "not printed",
            "the paper gives the conditions a, b but no interval; ours is exact: 0 ≤ c_r < c2",
            "stationary points of |P|²/|Q|², checked against the closed form c_r < c2 "
            "(docs/paper-notes.md)",
        )
    )
    for table, delays, cr, tno in (
        (PAPER_TABLE3, TABLE3_DELAYS, CR_STABLE, 3),
        (PAPER_TABLE4, TABLE4_DELAYS, CR_UNSTABLE, 4),
    ):
        for tau in delays:
            r = study.simulations[(cr, tau)]
            for k, name in enumerate(OUTPUT_NAMES):
                text = table[tau][k]
                reason = _FIT
                if name == "suspension_travel":
                    reason += "; the paper rounds travel to 0.1 mm"
                if not study.stability[cr].is_stable_at(tau):
                    reason = "unstable: RMS grows with the window length; " + _FIT
                rows.append(
                    _row(
                        f"Table {tno}, τ = {tau:g} s, RMS {SIGNAL_TITLES[name]}",
                        SIGNAL_UNITS[name],
                        text,
                        r.rms[name],
                        reason,
                        _SIM_PROOF,
                    )
                )
    for tau in TABLE4_DELAYS[1:]:
        for k, name in enumerate(OUTPUT_NAMES):
            rows.append(
                _row(
                    f"Table 4 growth, τ = {tau:g} s vs 0.024 s, {SIGNAL_TITLES[name]}",
                    "%",
                    PAPER_TABLE4_GROWTH[tau][k],
                    study.growth(tau, name),
                    "a ratio of RMS values: independent of h; depends on the unstated L "
                    "and window, and amplifies the cells' differences",
                    "ratio of the RMS values above",
                )
            )
    return rows


def paper_claims(study: PaperStudy) -> list[Claim]:
    """The paper's findings in words (section 4, conclusions), checked against our numbers."""
    claims = []
    s800 = study.stability[CR_STABLE]
    di = s800.delay_independent_gain or []
    claims.append(
        Claim(
            "section 4",
            "c_r = 800 N·s/m lies in the delay-stable range: stable at 0, 0.4, 0.8, 1.2 s",
            f"c_r stable for every delay: {' ∪ '.join(map(str, di))} N·s/m; "
            f"800 is {'inside' if s800.delay_independent else 'outside'}",
            s800.delay_independent,
        )
    )
    sims3 = [study.simulations[(CR_STABLE, t)] for t in TABLE3_DELAYS]
    acc = [r.rms["body_acceleration"] for r in sims3]
    best = TABLE3_DELAYS[int(np.argmin(acc))]
    claims.append(
        Claim(
            "Table 3",
            "body acceleration RMS is smallest at τ = 0.8 s",
            f"smallest at τ = {best:g} s ({min(acc):.4f} m/s²)",
            best == 0.8,
        )
    )
    for name in ("suspension_travel", "tire_load"):
        vals = [r.rms[name] for r in sims3]
        b = TABLE3_DELAYS[int(np.argmin(vals))]
        claims.append(
            Claim(
                "Table 3",
                f"{SIGNAL_TITLES[name]} RMS is smallest at τ = 0 s",
                f"smallest at τ = {b:g} s",
                b == 0.0,
            )
        )
    peaks = [r.peak["body_acceleration"] for r in sims3]
    claims.append(
        Claim(
            "Fig. 3",
            "τ = 0 s has the worst first peak of body acceleration",
            "peak |body acceleration|: "
            + ", ".join(f"{p:.3f}" for p in peaks)
            + " m/s² at τ = 0, 0.4, 0.8, 1.2 s",
            int(np.argmax(peaks)) == 0,
        )
    )
    ab = {t: study.rightmost[(CR_UNSTABLE, t)].spectral_abscissa for t in TABLE4_DELAYS}
    claims.append(
        Claim(
            "Fig. 4",
            "τ = 0.024 and 0.025 s converge, 0.024 s faster; 0.026 s diverges",
            "rightmost root real part: "
            + ", ".join(f"{ab[t]:+.3f} 1/s at {t:g} s" for t in TABLE4_DELAYS),
            ab[0.024] < ab[0.025] < 0 < ab[0.026],
        )
    )
    g = {t: study.growth(t, "body_acceleration") for t in TABLE4_DELAYS[1:]}
    claims.append(
        Claim(
            "Table 4",
            "RMS grows at 0.025 s but not by multiples; by multiples at 0.026 s",
            f"body acceleration +{g[0.025]:.1f} % at 0.025 s, +{g[0.026]:.0f} % at 0.026 s",
            g[0.025] < 100 < g[0.026],
        )
    )
    low = {
        (n, t): float(study.band_powers[(n, t)].share[0])
        for n in OUTPUT_NAMES
        for t in TABLE4_DELAYS
    }
    claims.append(
        Claim(
            "Figs. 5-7",
            "0-20 Hz power is clearly larger than the other bands",
            "0-20 Hz share of energy: "
            + ", ".join(
                f"{100 * min(low[(n, t)] for t in TABLE4_DELAYS):.2f} %" for n in OUTPUT_NAMES
            )
            + " (smallest over the three delays; body acceleration, travel, tire load)",
            all(v > 0.5 for v in low.values()),
        )
    )
    other = {
        t: float(np.sum(study.band_powers[("body_acceleration", t)].energy[1:]))
        for t in TABLE4_DELAYS
    }
    claims.append(
        Claim(
            "Figs. 5-7",
            "with growing delay the power of the other bands increases",
            "body acceleration energy above 20 Hz: "
            + ", ".join(f"{other[t]:.3g}" for t in TABLE4_DELAYS)
            + " (m/s²)²·s at 0.024, 0.025, 0.026 s",
            other[0.024] < other[0.025] < other[0.026],
        )
    )
    return claims


# ---------------------------------------------------------------------------
# Tables for the report
# ---------------------------------------------------------------------------


def _direction_text(d: int) -> str:
    return {1: "+1 destabilising", -1: "−1 stabilising"}.get(d, "0 touching")


def report_tables(
    study: PaperStudy, rows: Sequence[ComparisonRow] | None = None
) -> dict[str, Table]:
    """Every table of the report (also written as CSV), by name."""
    rows = compare_with_paper(study) if rows is None else rows
    t: dict[str, Table] = {}
    car = study.car
    t["parameters"] = Table(
        "parameters",
        "Model (paper Table 2) and road",
        [
            Column("parameter", "parameter"),
            Column("value", "value", ".6g"),
            Column("unit", "unit"),
            Column("source", "source"),
        ],
        [
            ["body (sprung) mass m2", car.sprung_mass, "kg", "Table 2"],
            ["wheel (unsprung) mass m1", car.unsprung_mass, "kg", "Table 2"],
            ["suspension stiffness k2", car.suspension_stiffness, "N/m", "Table 2"],
            ["tire stiffness k1", car.tire_stiffness, "N/m", "Table 2"],
            ["base damping c2", car.base_damping, "N·s/m", "Table 2"],
            ["adjustable damping c_r", "800 and 1300", "N·s/m", "section 4"],
            ["speed v", study.road.speed_m_s / KMH, "km/h", "section 4"],
            ["bump height h", study.road.height, "m", "fitted to Tables 3-4 (not printed)"],
            ["bump length L", study.road.length, "m", "fitted to Tables 3-4 (not printed)"],
            ["tire reaches the bump at", study.road.start, "s", "our choice"],
            ["simulated time = RMS window", study.duration, "s", "fitted (not printed)"],
        ],
    )
    # stability summary
    srows = []
    for cr, a in study.stability.items():
        di = a.delay_independent_gain or []
        srows.append(
            [
                cr,
                "stable" if a.tau0_stable else "unstable",
                ", ".join(f"{v:.6g}" for v in a.routh.first_column),
                " ∪ ".join(map(str, di)),
                "yes" if a.delay_independent else "no",
                len(a.crossings),
                a.critical_delay,
            ]
        )
    t["stability_summary"] = Table(
        "stability_summary",
        "Stability verdicts",
        [
            Column("c_r [N·s/m]", "cr_N_s_m", "g"),
            Column("τ = 0 (Routh)", "tau0_routh"),
            Column("Routh first column", "routh_first_column"),
            Column("c_r stable for every delay [N·s/m]", "delay_independent_cr_N_s_m"),
            Column("this c_r delay-independent", "delay_independent"),
            Column("crossings", "crossings"),
            Column("critical delay τ* [s]", "critical_delay_s", ".6f"),
        ],
        srows,
    )
    crows = []
    for cr, a in study.stability.items():
        for i, c in enumerate(a.crossings, start=1):
            crows.append(
                [
                    cr,
                    i,
                    c.omega,
                    c.frequency_hz,
                    c.cos_theta,
                    c.sin_theta,
                    c.theta,
                    c.delays[0] if c.delays else None,
                    c.period_of_delays,
                    _direction_text(c.direction),
                ]
            )
    t["crossings"] = Table(
        "crossings",
        "Crossings of the imaginary axis (eq. 21-30), c_r = 1300 N·s/m; eq. (31) order (ω descending)",
        [
            Column("c_r [N·s/m]", "cr_N_s_m", "g"),
            Column("i", "i"),
            Column("ω_i [rad/s]", "omega_rad_s", ".4f"),
            Column("f_i [Hz]", "frequency_hz", ".4f"),
            Column("cos θ_i", "cos_theta", ".5f"),
            Column("sin θ_i", "sin_theta", ".5f"),
            Column("θ_i [rad]", "theta_rad", ".4f"),
            Column("τ_i,0 [s]", "tau_i0_s", ".6f"),
            Column("2π/ω_i [s]", "delay_period_s", ".6f"),
            Column("direction sgn F′(ω_i)", "direction"),
        ],
        crows,
        note="c_r = 800 N·s/m has no crossing: F(ω) has no positive root (c_r < c2).",
    )
    wrows = []
    for cr, checks in study.segment_checks.items():
        for s in checks:
            wrows.append(
                [
                    cr,
                    s.lo,
                    s.hi,
                    s.hi - s.lo,
                    "stable" if s.analytic == 0 else "unstable",
                    s.analytic,
                    s.spectral,
                    "yes" if s.agree else "NO",
                ]
            )
    t["delay_segments"] = Table(
        "delay_segments",
        f"Delay segments between stability switches up to {SEGMENT_CHECK_TAU:g} s, "
        "each re-counted by an independent spectral method",
        [
            Column("c_r [N·s/m]", "cr_N_s_m", "g"),
            Column("from τ [s]", "tau_lo_s", ".6f"),
            Column("to τ [s]", "tau_hi_s", ".6f"),
            Column("width [s]", "width_s", ".6f"),
            Column("verdict", "verdict"),
            Column("roots Re s > 0 (analytic)", "unstable_roots_analytic"),
            Column("roots Re s > 0 (spectral)", "unstable_roots_spectral"),
            Column("agree", "agree"),
        ],
        wrows,
    )
    win_rows = []
    for cr, a in study.stability.items():
        for lo, hi in a.stable_delay_intervals:
            win_rows.append([cr, lo, hi, hi - lo, "yes" if hi >= a.tau_max else ""])
    t["stable_windows"] = Table(
        "stable_windows",
        f"Every stable delay window in [0, {TAU_MAX:g}] s",
        [
            Column("c_r [N·s/m]", "cr_N_s_m", "g"),
            Column("from τ [s]", "tau_lo_s", ".6f"),
            Column("to τ [s]", "tau_hi_s", ".6f"),
            Column("width [s]", "width_s", ".6f"),
            Column("reaches τ_max", "reaches_tau_max"),
        ],
        win_rows,
    )
    # Tables 3 and 4
    for tno, cr, delays, paper in (
        (3, CR_STABLE, TABLE3_DELAYS, PAPER_TABLE3),
        (4, CR_UNSTABLE, TABLE4_DELAYS, PAPER_TABLE4),
    ):
        trows = []
        for k, name in enumerate(OUTPUT_NAMES):
            for tau in delays:
                ours = study.simulations[(cr, tau)].rms[name]
                p = _value(paper[tau][k])
                row = [
                    SIGNAL_TITLES[name],
                    SIGNAL_UNITS[name],
                    tau,
                    paper[tau][k],
                    ours,
                    (ours - p) / p,
                ]
                if tno == 4:
                    if tau == delays[0]:
                        row += [None, None]
                    else:
                        row += [PAPER_TABLE4_GROWTH[tau][k], study.growth(tau, name)]
                trows.append(row)
        cols = [
            Column("RMS of", "index"),
            Column("unit", "unit"),
            Column("τ [s]", "tau_s", "g"),
            Column("paper", "paper"),
            Column("ours", "ours", ".5g"),
            Column("rel. diff.", "rel_diff", "+.2%"),
        ]
        if tno == 4:
            cols += [
                Column("paper growth [%]", "paper_growth_percent"),
                Column("our growth [%]", "our_growth_percent", ".2f"),
            ]
        t[f"table{tno}"] = Table(
            f"table{tno}",
            f"Table {tno}: RMS over the bump, c_r = {cr:g} N·s/m"
            + (" (growth relative to τ = 0.024 s)" if tno == 4 else ""),
            cols,
            trows,
        )
    rrows = []
    for (cr, tau), r in study.simulations.items():
        root = study.rightmost[(cr, tau)].roots[0]
        rate = root.real
        rrows.append(
            [
                cr,
                tau,
                "stable" if study.stability[cr].is_stable_at(tau) else "unstable",
                rate,
                root.imag / (2 * math.pi),
                (math.log(2) / rate) if rate > 0 else (-math.log(2) / rate if rate < 0 else None),
                "doubling" if rate > 0 else "halving",
                r.peak["body_acceleration"],
                r.tire_load_peak_ratio,
                r.tire_liftoff_ratio,
                None
                if r.tire_liftoff_ratio is None
                else ("yes" if r.tire_liftoff_ratio > 1 else "no"),
            ]
        )
    t["cases"] = Table(
        "cases",
        "Simulated cases: the rightmost characteristic root says how fast the bump's "
        "after-shake dies out (or grows)",
        [
            Column("c_r [N·s/m]", "cr_N_s_m", "g"),
            Column("τ [s]", "tau_s", "g"),
            Column("verdict", "verdict"),
            Column("max Re s [1/s]", "spectral_abscissa_1_s", "+.4f"),
            Column("its frequency [Hz]", "frequency_hz", ".3f"),
            Column("halving/doubling time [s]", "half_or_double_time_s", ".3g"),
            Column("envelope", "envelope"),
            Column("peak body acceleration [m/s²]", "peak_body_acceleration_m_s2", ".4g"),
            Column("peak |k1(z1 − q)| / static load", "peak_abs_tire_load_ratio", ".3f"),
            Column("max k1(z1 − q) / static load (unloading)", "tire_liftoff_ratio", ".3f"),
            Column("tire lifts off (unloading > 1)", "tire_lifts_off"),
        ],
        rrows,
        note="Dynamic tire load k1(z1 − q) > 0 unloads the tire; where it exceeds the static "
        "wheel load (m1 + m2) g the tire would leave the road (the linear model, like the "
        "paper's, ignores lift-off). The peak |k1(z1 − q)| counts compression too, so on its own "
        "it does not show lift-off"
        + "".join(
            f" (c_r = {cr:g} N·s/m, τ = {tau:g} s: peak |.| {r.tire_load_peak_ratio:.2f}, "
            f"unloading only {r.tire_liftoff_ratio:.2f})"
            for (cr, tau), r in list(study.simulations.items())
            if r.tire_liftoff_ratio is not None
            and r.tire_liftoff_ratio <= 1 < r.tire_load_peak_ratio
        )
        + ".",
    )
    brows = []
    band_cols: list[Column] = []
    for (name, tau), bp in study.band_powers.items():
        brows.append(
            [SIGNAL_TITLES[name], SIGNAL_UNITS[name], tau, bp.total_energy, *map(float, bp.share)]
        )
        if not band_cols:
            band_cols = [
                Column(f"share {lo:g}-{hi:.4g} Hz", f"share_{lo:g}_{hi:.4g}_hz", ".3%")
                for lo, hi in bp.bands
            ]
    t["band_power"] = Table(
        "band_power",
        "Figs. 5-7: share of each signal's energy per frequency band, c_r = 1300 N·s/m",
        [
            Column("signal", "signal"),
            Column("unit", "unit"),
            Column("τ [s]", "tau_s", "g"),
            Column("energy [unit²·s]", "energy", ".4g"),
            *band_cols,
        ],
        brows,
    )
    mrows = []
    for (cr, tau), c in study.comfort.items():
        mrows.append([cr, tau, c["bump_rms_m_s2"], c["bump_aw_m_s2"], c.get("random_aw_m_s2")])
    t["comfort"] = Table(
        "comfort",
        "ISO 2631-1 W_k weighted RMS body acceleration a_w",
        [
            Column("c_r [N·s/m]", "cr_N_s_m", "g"),
            Column("τ [s]", "tau_s", "g"),
            Column("bump: unweighted RMS [m/s²]", "bump_rms_m_s2", ".4f"),
            Column("bump: a_w [m/s²]", "bump_aw_m_s2", ".4f"),
            Column(
                f"ISO 8608 class {COMFORT_ROAD_CLASS}, {COMFORT_SPEED_KMH:g} km/h: a_w [m/s²]",
                "random_road_aw_m_s2",
                ".4f",
            ),
        ],
        mrows,
        note="Random road: a_w = sqrt(∫ |W_k H|² G_q df) from the exact frequency response "
        "(0.05-200 Hz, 20 000 log-spaced points: resolves the sharp wheel-mode peak near τ*); "
        "'—' where the car is unstable (no steady state).",
    )
    fr_cols = [Column("f [Hz]", "frequency_hz", ".5g")]
    fr_data = []
    for cr, frs in study.responses.items():
        for fr in frs:
            for name in OUTPUT_NAMES:
                fr_cols.append(
                    Column(
                        f"|{name}| c_r={cr:g} τ={fr.tau:g}", f"{name}_cr{cr:g}_tau{fr.tau:g}", ".4g"
                    )
                )
                fr_data.append(fr.gain(name))
    freqs = next(iter(study.responses.values()))[0].frequencies_hz
    t["frequency_response"] = Table(
        "frequency_response",
        "Exact frequency response gains (body acceleration [(m/s²)/m], travel [m/m], "
        "tire load [N/m])",
        fr_cols,
        [[float(f), *(float(d[i]) for d in fr_data)] for i, f in enumerate(freqs)],
    )
    t["paper_vs_computed"] = Table(
        "paper_vs_computed",
        "Paper vs computed: every number the paper prints",
        [
            Column("quantity", "quantity"),
            Column("unit", "unit"),
            Column("paper", "paper"),
            Column("ours", "ours", ".6g"),
            Column("rel. diff.", "rel_diff", "+.2%"),
            Column("status", "status"),
            Column("reason", "reason"),
            Column("how ours is checked", "proof"),
        ],
        [
            [r.quantity, r.unit, r.paper, r.ours, r.rel_diff, r.status, r.reason, r.proof]
            for r in rows
        ],
    )
    claims = paper_claims(study)
    t["claims"] = Table(
        "claims",
        "The paper's findings in words, checked",
        [
            Column("where", "where"),
            Column("the paper says", "paper"),
            Column("our numbers", "ours"),
            Column("holds", "holds"),
        ],
        [[c.where, c.paper, c.ours, "yes" if c.holds else "no"] for c in claims],
    )
    return t


def environment() -> dict:
    """Versions for the report's reproducibility note."""
    import platform

    import numpy
    import scipy

    return {
        "delaysusp": __version__,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "platform": platform.platform(),
    }
