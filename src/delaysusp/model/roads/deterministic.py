"""Deterministic roads: the paper's speed bump (eq. 39) and step, sine and swept-sine inputs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import KMH, DrivenRoad, Road, check_number, times_inside

__all__ = [
    "SpeedBump",
    "StepRoad",
    "SineRoad",
    "SweptSineRoad",
    "PAPER_FIT_BUMP",
    "PAPER_FIT_DURATION",
]


@dataclass(frozen=True)
class SpeedBump(DrivenRoad):
    """The paper's speed bump, eq. (39) of [1]_.

    .. math:: q(t) = \\frac{h}{2}\\left(1 - \\cos 2\\pi f (t - t_0)\\right),
        \\quad 0 \\le t - t_0 \\le L / v, \\qquad f = v / L   \\qquad (39)

    and ``q = 0`` elsewhere. The paper drives over it at 10 km/h but gives
    neither ``h`` nor ``L``. Defaults: ``h = 0.05`` m and ``L = 0.3`` m, a
    typical short road hump (residential speed bumps are 0.05-0.10 m high
    and 0.3-0.6 m long in the direction of travel), reached at
    ``t0 = 0.25`` s. ``L`` is the choice that reproduces the paper: with
    ``L = 0.3`` m, an RMS window of 10 s and ``h = 0.0457`` m
    (:data:`PAPER_FIT_BUMP`; RMS is proportional to ``h``) all 21 RMS values
    of Tables 3 and 4 are matched within 2 % (Table 3 within 0.7 %), while
    with ``L = 0.4`` or ``0.5`` m no single height fits the tables (the
    ratios between their cells do not match).
    ``q`` is C1 at both ends (its second derivative jumps), so ``t0`` and
    ``t0 + L / v`` are breakpoints.

    Parameters
    ----------
    height : float
        Bump height ``h`` [m], >= 0. Default 0.05.
    length : float
        Bump length ``L`` along the road [m], > 0. Default 0.3.
    speed_m_s : float
        Vehicle speed ``v`` [m/s], > 0. Default 10 km/h (``10 * KMH``); see
        also :meth:`at_kmh` and :attr:`speed_kmh`.
    start : float
        Time ``t0`` when the tire reaches the bump [s], >= 0. Default 0.25.
    """

    height: float = 0.05
    length: float = 0.3
    speed_m_s: float = 10.0 * KMH
    start: float = 0.25

    def __post_init__(self) -> None:
        object.__setattr__(self, "height", check_number("height", self.height, nonneg=True))
        object.__setattr__(self, "length", check_number("length", self.length, positive=True))
        object.__setattr__(
            self, "speed_m_s", check_number("speed_m_s", self.speed_m_s, positive=True)
        )
        object.__setattr__(self, "start", check_number("start", self.start, nonneg=True))

    @property
    def frequency(self) -> float:
        """Excitation frequency ``f = v / L`` [Hz] (eq. 39)."""
        return self.speed_m_s / self.length

    @property
    def max_frequency(self) -> float:  # type: ignore[override]
        return self.frequency

    @property
    def crossing_time(self) -> float:
        """Time the tire spends on the bump ``L / v`` [s]."""
        return self.length / self.speed_m_s

    def _phase(self, t):
        t = np.asarray(t, dtype=float)
        s = t - self.start
        on = (s >= 0.0) & (s <= self.crossing_time)
        return 2.0 * np.pi * self.frequency * s, on

    def displacement(self, t):
        """``q(t)`` [m], eq. (39)."""
        phase, on = self._phase(t)
        return np.where(on, 0.5 * self.height * (1.0 - np.cos(phase)), 0.0)

    def velocity(self, t):
        """``q'(t) = pi f h sin(2 pi f (t - t0))`` on the bump [m/s]."""
        phase, on = self._phase(t)
        return np.where(on, np.pi * self.frequency * self.height * np.sin(phase), 0.0)

    def breakpoints(self, duration: float) -> np.ndarray:
        return times_inside([self.start, self.start + self.crossing_time], duration)

    def to_dict(self) -> dict:
        return {
            "kind": "bump",
            "height_m": self.height,
            "length_m": self.length,
            "speed_m_s": self.speed_m_s,
            "start_s": self.start,
        }


#: Bump that best reproduces Tables 3-4 of [1]_ with a 10 s RMS window (fitted, see SpeedBump).
PAPER_FIT_BUMP = SpeedBump(height=0.0457, length=0.3, speed_m_s=10.0 * KMH, start=0.25)
#: RMS window [s] used with :data:`PAPER_FIT_BUMP`.
PAPER_FIT_DURATION = 10.0


@dataclass(frozen=True)
class StepRoad(Road):
    """A step of ``height`` [m] at time ``start`` [s] (``q`` jumps; right-continuous)."""

    height: float = 0.01
    start: float = 0.5

    def __post_init__(self) -> None:
        object.__setattr__(self, "height", check_number("height", self.height))
        object.__setattr__(self, "start", check_number("start", self.start, nonneg=True))

    def displacement(self, t):
        t = np.asarray(t, dtype=float)
        return np.where(t >= self.start, self.height, 0.0)

    def velocity(self, t):
        """Zero except at the jump (a Dirac impulse not represented) [m/s]."""
        return np.zeros_like(np.asarray(t, dtype=float))

    def breakpoints(self, duration: float) -> np.ndarray:
        return times_inside([self.start], duration)

    def to_dict(self) -> dict:
        return {"kind": "step", "height_m": self.height, "start_s": self.start}


@dataclass(frozen=True)
class SineRoad(Road):
    """Harmonic input ``q = a sin(2 pi f (t - t0))`` for ``t >= t0``, 0 before.

    Parameters
    ----------
    amplitude : float
        ``a`` [m].
    frequency : float
        ``f`` [Hz], > 0.
    start : float
        ``t0`` [s], >= 0 (``q'`` jumps there).
    """

    amplitude: float = 0.01
    frequency: float = 1.0
    start: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", check_number("amplitude", self.amplitude))
        object.__setattr__(
            self, "frequency", check_number("frequency", self.frequency, positive=True)
        )
        object.__setattr__(self, "start", check_number("start", self.start, nonneg=True))

    @property
    def max_frequency(self) -> float:  # type: ignore[override]
        return self.frequency

    def displacement(self, t):
        t = np.asarray(t, dtype=float)
        s = t - self.start
        return np.where(s >= 0, self.amplitude * np.sin(2 * np.pi * self.frequency * s), 0.0)

    def velocity(self, t):
        t = np.asarray(t, dtype=float)
        s = t - self.start
        w = 2 * np.pi * self.frequency
        return np.where(s >= 0, self.amplitude * w * np.cos(w * s), 0.0)

    def breakpoints(self, duration: float) -> np.ndarray:
        return times_inside([self.start], duration)

    def to_dict(self) -> dict:
        return {
            "kind": "sine",
            "amplitude_m": self.amplitude,
            "frequency_hz": self.frequency,
            "start_s": self.start,
        }


@dataclass(frozen=True)
class SweptSineRoad(Road):
    """Linear chirp ``q = a sin(2 pi (f0 s + (f1 - f0) s^2 / (2 T)))``, ``s = t - t0`` in [0, T].

    Parameters
    ----------
    amplitude : float
        ``a`` [m].
    f_start, f_end : float
        Start and end frequency [Hz], > 0.
    sweep_time : float
        Sweep duration ``T`` [s], > 0; ``q = 0`` outside ``[t0, t0 + T]``.
    start : float
        ``t0`` [s], >= 0.
    """

    amplitude: float = 0.01
    f_start: float = 0.5
    f_end: float = 20.0
    sweep_time: float = 10.0
    start: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", check_number("amplitude", self.amplitude))
        object.__setattr__(self, "f_start", check_number("f_start", self.f_start, positive=True))
        object.__setattr__(self, "f_end", check_number("f_end", self.f_end, positive=True))
        object.__setattr__(
            self, "sweep_time", check_number("sweep_time", self.sweep_time, positive=True)
        )
        object.__setattr__(self, "start", check_number("start", self.start, nonneg=True))

    @property
    def max_frequency(self) -> float:  # type: ignore[override]
        return max(self.f_start, self.f_end)

    def _s(self, t):
        s = np.asarray(t, dtype=float) - self.start
        return s, (s >= 0) & (s <= self.sweep_time)

    def displacement(self, t):
        s, on = self._s(t)
        k = (self.f_end - self.f_start) / self.sweep_time
        phase = 2 * np.pi * (self.f_start * s + 0.5 * k * s * s)
        return np.where(on, self.amplitude * np.sin(phase), 0.0)

    def velocity(self, t):
        s, on = self._s(t)
        k = (self.f_end - self.f_start) / self.sweep_time
        phase = 2 * np.pi * (self.f_start * s + 0.5 * k * s * s)
        rate = 2 * np.pi * (self.f_start + k * s)
        return np.where(on, self.amplitude * rate * np.cos(phase), 0.0)

    def breakpoints(self, duration: float) -> np.ndarray:
        return times_inside([self.start, self.start + self.sweep_time], duration)

    def to_dict(self) -> dict:
        return {
            "kind": "sweep",
            "amplitude_m": self.amplitude,
            "f_start_hz": self.f_start,
            "f_end_hz": self.f_end,
            "sweep_time_s": self.sweep_time,
            "start_s": self.start,
        }
