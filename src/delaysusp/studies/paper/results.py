"""What the paper study computed: :class:`PaperStudy` and the cases it is made of.

A :class:`PaperStudy` holds one :class:`DampingCase` per adjustable damping of
section 4 (``c_r = 800`` and ``1300`` N*s/m), each with its stability analysis,
its independent checks and its :class:`BumpCase` simulations, plus the
spectra of Figs. 5-7, the root locus and the stability charts.
:func:`~.study.run_study` builds it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ...analysis.chart import StabilityChart
from ...analysis.locus import RootLocus
from ...analysis.response import FrequencyResponse
from ...analysis.roots import CharacteristicRoots
from ...analysis.stability import StabilityAnalysis
from ...model.outputs import OUTPUT_NAMES, Quantity
from ...model.quarter_car import QuarterCar
from ...model.roads import ISO8608Road, SpeedBump
from ...signals.timefreq import BandPower, Spectrogram
from ...simulation.simulate import SimulationResult
from .checks import CriticalCheck, CrossingCheck, SegmentCheck

if TYPE_CHECKING:  # annotations only: their modules import scipy.linalg and scipy.optimize
    from ..vehicle_margins import VehicleMargins
    from .real_damper import RealDamperCase

__all__ = ["Comfort", "BumpCase", "DampingCase", "SignalSpectrum", "PaperStudy"]


@dataclass(frozen=True)
class Comfort:
    """Body acceleration of one case as a passenger feels it (ISO 2631-1).

    Attributes
    ----------
    bump_rms : float
        Unweighted RMS over the bump [m/s^2].
    bump_aw : float
        W_k weighted RMS ``a_w`` over the bump [m/s^2].
    random_aw : float or None
        ``a_w`` on :data:`~.study.COMFORT_ROAD` from the exact frequency response
        [m/s^2]; ``None`` where the car is unstable (no steady state).
    """

    bump_rms: float
    bump_aw: float
    random_aw: float | None

    def to_dict(self) -> dict:
        return {
            "bump_aw_m_s2": self.bump_aw,
            "bump_rms_m_s2": self.bump_rms,
            "random_aw_m_s2": self.random_aw,
        }


def _root_dict(r: CharacteristicRoots) -> dict | None:
    if not len(r.roots):
        return None
    s = r.roots[0]
    return {"re": float(s.real), "im": float(s.imag), "frequency_hz": float(s.imag / (2 * math.pi))}


@dataclass(frozen=True, eq=False)
class BumpCase:
    """One ``(c_r, tau)`` of Table 3 or 4, driven over the bump.

    Attributes
    ----------
    cr : float
        Adjustable damping [N*s/m].
    tau : float
        Delay [s].
    stable : bool
        Verdict of the exact analysis at ``tau``.
    simulation : SimulationResult
        With series.
    rightmost : CharacteristicRoots
        Rightmost characteristic roots: how fast the after-shake dies out (or grows).
    comfort : Comfort
    """

    cr: float
    tau: float
    stable: bool
    simulation: SimulationResult
    rightmost: CharacteristicRoots
    comfort: Comfort

    @property
    def rightmost_root(self) -> complex:
        """The rightmost characteristic root [1/s]."""
        return complex(self.rightmost.roots[0])

    def to_dict(self) -> dict:
        return {
            **self.simulation.to_dict(),
            "rightmost_root": _root_dict(self.rightmost),
            "comfort": self.comfort.to_dict(),
        }


@dataclass(frozen=True, eq=False)
class DampingCase:
    """One adjustable damping of section 4 and everything computed for it.

    Attributes
    ----------
    cr : float
        Adjustable damping [N*s/m].
    car : QuarterCar
        The study's car with this ``c_r``.
    stability : StabilityAnalysis
        Delays ``[0, TAU_MAX]``.
    segment_checks, crossing_checks : tuple
        Independent spectral checks of ``stability`` (:mod:`.checks`).
    cases : tuple of BumpCase
        The paper's delays for this damping, in the order of its table.
    responses : tuple of FrequencyResponse
        Exact frequency response at the same delays.
    """

    cr: float
    car: QuarterCar
    stability: StabilityAnalysis
    segment_checks: tuple[SegmentCheck, ...]
    crossing_checks: tuple[CrossingCheck, ...]
    cases: tuple[BumpCase, ...]
    responses: tuple[FrequencyResponse, ...]

    @property
    def delays(self) -> tuple[float, ...]:
        """Delays of :attr:`cases` [s]."""
        return tuple(c.tau for c in self.cases)

    def case(self, tau: float) -> BumpCase:
        """The case at delay ``tau`` [s] (one of :attr:`delays`)."""
        for c in self.cases:
            if c.tau == tau:
                return c
        raise ValueError(f"no case at tau = {tau:g} s; delays: {self.delays}")

    def rms_growth(self, tau: float, name: str) -> float:
        """Growth [%] of the RMS of output ``name`` at ``tau`` over the first delay (Table 4)."""
        base = self.cases[0].simulation.rms[name]
        return 100.0 * (self.case(tau).simulation.rms[name] / base - 1.0)

    def stability_dict(self) -> dict:
        """The stability analysis with its independent checks, JSON-ready."""
        return {
            **self.stability.to_dict(),
            "segment_checks": [c.to_dict() for c in self.segment_checks],
            "crossing_checks": [c.to_dict() for c in self.crossing_checks],
        }


@dataclass(frozen=True, eq=False)
class SignalSpectrum:
    """Spectrogram and band power of one output at one delay (Figs. 5-7, ``c_r = 1300``)."""

    signal: Quantity
    tau: float
    spectrogram: Spectrogram
    band_power: BandPower


@dataclass(frozen=True, eq=False)
class PaperStudy:
    """Everything :func:`run_study` computed.

    Attributes
    ----------
    car : QuarterCar
        Table 2 car (its ``adjustable_damping`` is replaced per damping case).
    road : SpeedBump
        Bump of the simulations (fitted, :data:`~delaysusp.model.roads.PAPER_FIT_BUMP`).
    duration : float
        Simulated time and RMS window [s].
    cr_stable : DampingCase
        ``c_r = 800`` N*s/m (:data:`~.data.CR_STABLE`): Fig. 3 / Table 3, stable for every delay.
    cr_unstable : DampingCase
        ``c_r = 1300`` N*s/m (:data:`~.data.CR_UNSTABLE`): Fig. 4 / Table 4, unstable past ``tau*``.
    critical_check : CriticalCheck
        Spectral root counts just before and after ``tau*`` of ``cr_unstable``.
    spectra : tuple of SignalSpectrum
        Figs. 5-7: each output at each Table 4 delay (delay-major order).
    locus : RootLocus
        ``c_r = 1300``, ``tau`` in [0, 0.3] s.
    chart_wide, chart_zoom : StabilityChart
        ``(c_r, tau)`` charts, ``tau`` up to 1.3 s and up to 0.1 s.
    comfort_road : ISO8608Road
        Stationary road of :attr:`Comfort.random_aw`.
    segment_check_tau : float
        Delay up to which segments are re-counted spectrally [s].
    vehicle_margins : VehicleMargins
        ``c_r = 1300`` per corner on the full car, its half car and its corners
        (:func:`~delaysusp.studies.vehicle_margins.vehicle_margins`).
    real_damper : RealDamperCase
        The limit cycle at 0.026 s with a damper saturating at 2000 N, beside
        the linear model's growth (:mod:`.real_damper`, issue 15).
    seconds : dict of str to float
        Wall time per step [s].
    """

    car: QuarterCar
    road: SpeedBump
    duration: float
    cr_stable: DampingCase
    cr_unstable: DampingCase
    critical_check: CriticalCheck
    spectra: tuple[SignalSpectrum, ...]
    locus: RootLocus
    chart_wide: StabilityChart
    chart_zoom: StabilityChart
    comfort_road: ISO8608Road
    segment_check_tau: float
    vehicle_margins: VehicleMargins | None = None
    real_damper: RealDamperCase | None = None
    seconds: dict[str, float] = field(default_factory=dict)

    @property
    def dampings(self) -> tuple[DampingCase, DampingCase]:
        """``(cr_stable, cr_unstable)``."""
        return (self.cr_stable, self.cr_unstable)

    @property
    def bump_cases(self) -> tuple[BumpCase, ...]:
        """Every simulated case, Table 3 then Table 4."""
        return self.cr_stable.cases + self.cr_unstable.cases

    @property
    def charts(self) -> tuple[StabilityChart, StabilityChart]:
        """``(chart_wide, chart_zoom)``."""
        return (self.chart_wide, self.chart_zoom)

    @property
    def critical_delay(self) -> float:
        """Critical delay of ``c_r = 1300`` [s]."""
        return float(self.cr_unstable.stability.critical_delay)

    @property
    def crossings_hz(self) -> list[float]:
        """Crossing frequencies ``omega_i / 2 pi`` of ``c_r = 1300`` [Hz]."""
        return [c.frequency_hz for c in self.cr_unstable.stability.crossings]

    def spectra_of(self, name: str) -> tuple[SignalSpectrum, ...]:
        """Spectra of output ``name`` at each Table 4 delay."""
        return tuple(s for s in self.spectra if s.signal.name == name)

    def spectrum(self, name: str, tau: float) -> SignalSpectrum:
        """Spectrum of output ``name`` at delay ``tau`` [s]."""
        for s in self.spectra_of(name):
            if s.tau == tau:
                return s
        raise ValueError(f"no spectrum of {name!r} at tau = {tau:g} s")

    def to_dict(self) -> dict:
        """All numbers, JSON-ready (no series)."""
        growth = self.cr_unstable
        return {
            "model": self.car.to_dict(),
            "road": self.road.to_dict(),
            "duration_s": self.duration,
            "stability": {f"cr={d.cr:g}": d.stability_dict() for d in self.dampings},
            "critical_checks": self.critical_check.to_dict(),
            "simulations": {f"cr={c.cr:g},tau={c.tau:g}": c.to_dict() for c in self.bump_cases},
            "table4_growth_percent": {
                f"tau={tau:g}": {n: growth.rms_growth(tau, n) for n in OUTPUT_NAMES}
                for tau in growth.delays[1:]
            },
            "band_power": {
                f"{s.signal.name},tau={s.tau:g}": {
                    **s.band_power.to_dict(),
                    "spectrogram": s.spectrogram.to_dict(),
                }
                for s in self.spectra
            },
            "root_locus": {
                "cr": self.cr_unstable.cr,
                "tau_s": self.locus.taus.tolist(),
                "spectral_abscissa": self.locus.spectral_abscissa.tolist(),
                "sign_changes_s": self.locus.sign_changes().tolist(),
            },
            "charts": {"wide": self.chart_wide.to_dict(), "zoom": self.chart_zoom.to_dict()},
            "frequency_response_peaks": {
                f"cr={d.cr:g},tau={fr.tau:g}": _response_peaks(fr)
                for d in self.dampings
                for fr in d.responses
            },
            "vehicle_margins": (
                None if self.vehicle_margins is None else self.vehicle_margins.to_dict()
            ),
            "real_damper": None if self.real_damper is None else self.real_damper.to_dict(),
            "seconds": dict(self.seconds),
        }


def _response_peaks(fr: FrequencyResponse) -> dict:
    out: dict = {"stable": fr.stable}
    for name in OUTPUT_NAMES:
        gain = fr.gain(name)
        out[name] = {
            "peak_gain": float(np.max(gain)),
            "at_hz": float(fr.frequencies_hz[np.argmax(gain)]),
        }
    return out
