"""Road inputs under the tire: displacement ``q(t)`` [m] and velocity ``q'(t)`` [m/s].

Every road is a frozen dataclass with vectorised ``displacement(t)`` and
``velocity(t)`` (``t`` [s], scalar or array; right-continuous at jumps) and
``breakpoints(duration)``: the times in ``(0, duration)`` [s] where ``q`` or one
of its first few derivatives is discontinuous. The integrator places step
boundaries there (and at their delay-propagated copies) so that a fixed-step
4th-order method keeps its order across the road's corners.
``max_frequency`` [Hz] is the highest frequency the road excites (``0`` when
it has no characteristic frequency); the default step uses it.

Roads
-----
SpeedBump
    The paper's speed bump, eq. (39) of [1]_.
ISO8608Road
    Random road of ISO 8608 classes A-H by harmonic superposition [2]_.
StepRoad, SineRoad, SweptSineRoad
    Deterministic test inputs.
ProfileRoad
    A measured profile (distance [m], height [m]) driven at constant speed.

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
.. [2] ISO 8608:2016 "Mechanical vibration - Road surface profiles -
   Reporting of measured data".
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

__all__ = [
    "Road",
    "SpeedBump",
    "ISO8608Road",
    "StepRoad",
    "SineRoad",
    "SweptSineRoad",
    "ProfileRoad",
    "ISO8608_GD_N0",
    "KMH",
    "PAPER_FIT_BUMP",
    "PAPER_FIT_DURATION",
]

#: One km/h in m/s.
KMH = 1.0 / 3.6

#: ISO 8608 geometric-mean displacement PSD ``G_d(n0)`` [m^3] at ``n0 = 0.1`` cycles/m.
ISO8608_GD_N0 = {
    "A": 16e-6,
    "B": 64e-6,
    "C": 256e-6,
    "D": 1024e-6,
    "E": 4096e-6,
    "F": 16384e-6,
    "G": 65536e-6,
    "H": 262144e-6,
}

RoadClass = Literal["A", "B", "C", "D", "E", "F", "G", "H"]


def _check(name: str, value: float, *, positive: bool = False, nonneg: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if positive and value <= 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    if nonneg and value < 0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return value


def _inside(times, duration: float) -> np.ndarray:
    b = np.asarray(sorted(set(float(x) for x in times)), dtype=float)
    return b[(b > 0.0) & (b < duration)]


class Road:
    """Base class: what the integrator needs from a road input."""

    #: Highest excited frequency [Hz]; 0 when not applicable.
    max_frequency: float = 0.0

    def displacement(self, t):  # pragma: no cover - abstract
        """Road displacement under the tire ``q(t)`` [m]."""
        raise NotImplementedError

    def velocity(self, t):  # pragma: no cover - abstract
        """Road velocity ``q'(t)`` [m/s]."""
        raise NotImplementedError

    def breakpoints(self, duration: float) -> np.ndarray:
        """Times in ``(0, duration)`` [s] where ``q`` or a low derivative jumps."""
        return np.zeros(0)

    def to_dict(self) -> dict:
        """Parameters as a JSON-ready dict, with the road ``kind``."""
        raise NotImplementedError  # pragma: no cover


class _DrivenRoad(Road):
    """A road driven over at a constant speed, held as ``speed_m_s`` [m/s].

    The unit is in the name: ``speed=`` is refused as an unknown keyword, so a
    speed in km/h cannot pass for one in m/s unnoticed. :meth:`at_kmh` builds
    the road from a speed in km/h.
    """

    speed_m_s: float

    @property
    def speed_kmh(self) -> float:
        """Vehicle speed [km/h]."""
        return self.speed_m_s / KMH

    @classmethod
    def at_kmh(cls, speed_kmh: float, /, **parameters):
        """The road driven at ``speed_kmh`` [km/h]; ``parameters`` as for the constructor.

        >>> SpeedBump.at_kmh(36.0).speed_m_s
        10.0
        """
        if "speed_m_s" in parameters:
            raise TypeError("give the speed once: at_kmh(speed_kmh) or the constructor's speed_m_s")
        return cls(speed_m_s=_check("speed_kmh", speed_kmh, positive=True) * KMH, **parameters)


@dataclass(frozen=True)
class SpeedBump(_DrivenRoad):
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
        object.__setattr__(self, "height", _check("height", self.height, nonneg=True))
        object.__setattr__(self, "length", _check("length", self.length, positive=True))
        object.__setattr__(self, "speed_m_s", _check("speed_m_s", self.speed_m_s, positive=True))
        object.__setattr__(self, "start", _check("start", self.start, nonneg=True))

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
        return _inside([self.start, self.start + self.crossing_time], duration)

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
        object.__setattr__(self, "height", _check("height", self.height))
        object.__setattr__(self, "start", _check("start", self.start, nonneg=True))

    def displacement(self, t):
        t = np.asarray(t, dtype=float)
        return np.where(t >= self.start, self.height, 0.0)

    def velocity(self, t):
        """Zero except at the jump (a Dirac impulse not represented) [m/s]."""
        return np.zeros_like(np.asarray(t, dtype=float))

    def breakpoints(self, duration: float) -> np.ndarray:
        return _inside([self.start], duration)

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
        object.__setattr__(self, "amplitude", _check("amplitude", self.amplitude))
        object.__setattr__(self, "frequency", _check("frequency", self.frequency, positive=True))
        object.__setattr__(self, "start", _check("start", self.start, nonneg=True))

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
        return _inside([self.start], duration)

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
        object.__setattr__(self, "amplitude", _check("amplitude", self.amplitude))
        object.__setattr__(self, "f_start", _check("f_start", self.f_start, positive=True))
        object.__setattr__(self, "f_end", _check("f_end", self.f_end, positive=True))
        object.__setattr__(self, "sweep_time", _check("sweep_time", self.sweep_time, positive=True))
        object.__setattr__(self, "start", _check("start", self.start, nonneg=True))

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
        return _inside([self.start, self.start + self.sweep_time], duration)

    def to_dict(self) -> dict:
        return {
            "kind": "sweep",
            "amplitude_m": self.amplitude,
            "f_start_hz": self.f_start,
            "f_end_hz": self.f_end,
            "sweep_time_s": self.sweep_time,
            "start_s": self.start,
        }


def _smoothstep(u):
    """Quintic ramp 0 -> 1 on [0, 1], C2 at both ends."""
    u = np.clip(u, 0.0, 1.0)
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u))


def _dsmoothstep(u):
    inside = (u > 0) & (u < 1)
    u = np.clip(u, 0.0, 1.0)
    return np.where(inside, 30.0 * u * u * (1.0 - u) ** 2, 0.0)


@dataclass(frozen=True)
class ISO8608Road(_DrivenRoad):
    """Random road of ISO 8608 class A-H by harmonic superposition [2]_.

    Displacement PSD ``G_d(n) = G_d(n0) (n / n0)^(-w)``, ``n0 = 0.1`` cycles/m,
    waviness ``w = 2``, geometric-mean ``G_d(n0)`` of the class
    (:data:`ISO8608_GD_N0`). The profile is a sum of ``harmonics`` cosines at
    log-spaced spatial frequencies in ``[n_min, n_max]`` with amplitudes
    ``sqrt(2 G_d(n_i) dn_i)`` and seeded uniform random phases, so its PSD
    integrates to the standard's over each band. It is driven at ``v = speed_m_s``
    [m/s]: ``q(t) = r(v t) * ramp(t)``, where a C2 quintic ramp over ``ramp_time``
    lets the car start from rest on a level road.

    Parameters
    ----------
    road_class : {"A", ..., "H"}
        ISO 8608 class.
    speed_m_s : float
        Vehicle speed [m/s], > 0. Default 20 m/s (72 km/h); see :meth:`at_kmh`.
    seed : int
        Seed for the phases (same seed -> same road).
    n_min, n_max : float
        Spatial frequency band [cycles/m]. Default 0.011 .. 2.83 (the standard's range).
    harmonics : int
        Number of cosines. Default 200.
    ramp_time : float
        Fade-in time [s], >= 0. Default 0.5.
    """

    road_class: RoadClass = "C"
    speed_m_s: float = 20.0
    seed: int = 0
    n_min: float = 0.011
    n_max: float = 2.83
    harmonics: int = 200
    ramp_time: float = 0.5
    _n: np.ndarray = field(init=False, repr=False, compare=False)
    _amp: np.ndarray = field(init=False, repr=False, compare=False)
    _phase: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        cls = str(self.road_class).upper()
        if cls not in ISO8608_GD_N0:
            raise ValueError(f"road_class must be one of A-H, got {self.road_class!r}")
        object.__setattr__(self, "road_class", cls)
        object.__setattr__(self, "speed_m_s", _check("speed_m_s", self.speed_m_s, positive=True))
        object.__setattr__(self, "n_min", _check("n_min", self.n_min, positive=True))
        object.__setattr__(self, "n_max", _check("n_max", self.n_max, positive=True))
        object.__setattr__(self, "ramp_time", _check("ramp_time", self.ramp_time, nonneg=True))
        if self.n_max <= self.n_min:
            raise ValueError("n_max must exceed n_min")
        if isinstance(self.harmonics, bool) or int(self.harmonics) != self.harmonics:
            raise ValueError(f"harmonics must be an integer, got {self.harmonics!r}")
        if self.harmonics < 1:
            raise ValueError("harmonics must be >= 1")
        if isinstance(self.seed, bool) or int(self.seed) != self.seed or self.seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {self.seed!r}")
        edges = np.geomspace(self.n_min, self.n_max, int(self.harmonics) + 1)
        n = np.sqrt(edges[:-1] * edges[1:])
        dn = np.diff(edges)
        n0 = 0.1
        gd = ISO8608_GD_N0[cls] * (n / n0) ** -2.0  # ISO 8608, waviness w = 2
        amp = np.sqrt(2.0 * gd * dn)
        phase = np.random.default_rng(int(self.seed)).uniform(0.0, 2.0 * np.pi, n.size)
        for name, arr in (("_n", n), ("_amp", amp), ("_phase", phase)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def max_frequency(self) -> float:  # type: ignore[override]
        return self.n_max * self.speed_m_s

    def psd(self, n):
        """One-sided displacement PSD ``G_d(n)`` [m^3] at spatial frequency ``n`` [cycles/m]."""
        return ISO8608_GD_N0[self.road_class] * (np.asarray(n, dtype=float) / 0.1) ** -2.0

    def profile(self, x):
        """Road height ``r(x)`` [m] at distance ``x`` [m] (no fade-in)."""
        x = np.asarray(x, dtype=float)
        arg = 2.0 * np.pi * np.multiply.outer(x, self._n) + self._phase
        return np.cos(arg) @ self._amp

    def _profile_rate(self, x):
        x = np.asarray(x, dtype=float)
        arg = 2.0 * np.pi * np.multiply.outer(x, self._n) + self._phase
        return -np.sin(arg) @ (self._amp * 2.0 * np.pi * self._n)

    def _ramp(self, t):
        if self.ramp_time == 0:
            return np.where(np.asarray(t) >= 0, 1.0, 0.0), np.zeros_like(np.asarray(t, float))
        u = np.asarray(t, dtype=float) / self.ramp_time
        return _smoothstep(u), _dsmoothstep(u) / self.ramp_time

    def displacement(self, t):
        t = np.asarray(t, dtype=float)
        r, _ = self._ramp(t)
        return r * self.profile(self.speed_m_s * np.maximum(t, 0.0))

    def velocity(self, t):
        t = np.asarray(t, dtype=float)
        r, dr = self._ramp(t)
        x = self.speed_m_s * np.maximum(t, 0.0)
        return dr * self.profile(x) + r * self.speed_m_s * self._profile_rate(x)

    def breakpoints(self, duration: float) -> np.ndarray:
        return _inside([self.ramp_time], duration)

    def to_dict(self) -> dict:
        return {
            "kind": "iso8608",
            "road_class": self.road_class,
            "speed_m_s": self.speed_m_s,
            "seed": int(self.seed),
            "n_min_cycles_m": self.n_min,
            "n_max_cycles_m": self.n_max,
            "harmonics": int(self.harmonics),
            "ramp_time_s": self.ramp_time,
        }


@dataclass(frozen=True, eq=False)
class ProfileRoad(_DrivenRoad):
    """A measured profile driven at constant speed.

    Heights between samples follow a C2 cubic spline; the tire reaches the
    first sample at ``t = start`` and the profile is shifted so that it starts
    at height 0; before it ``q = 0``, after the last sample ``q`` holds the
    last height.

    Parameters
    ----------
    distance : array_like
        Sample positions [m], strictly increasing.
    height : array_like
        Heights [m].
    speed_m_s : float
        Vehicle speed [m/s], > 0. Default 10 m/s (36 km/h); see :meth:`at_kmh`.
    start : float
        Time the tire reaches the first sample [s], >= 0.
    """

    distance: np.ndarray
    height: np.ndarray
    speed_m_s: float = 10.0
    start: float = 0.0
    _spline: object = field(init=False, repr=False)

    def __post_init__(self) -> None:
        from scipy.interpolate import CubicSpline

        d = np.array(self.distance, dtype=float).ravel()
        h = np.array(self.height, dtype=float).ravel()
        if d.size != h.size or d.size < 2:
            raise ValueError("distance and height need the same length, at least 2 samples")
        if not (np.all(np.isfinite(d)) and np.all(np.isfinite(h))):
            raise ValueError("profile values must be finite")
        if np.any(np.diff(d) <= 0):
            raise ValueError("distance must be strictly increasing")
        h = h - h[0]
        d.setflags(write=False)
        h.setflags(write=False)
        object.__setattr__(self, "distance", d)
        object.__setattr__(self, "height", h)
        object.__setattr__(self, "speed_m_s", _check("speed_m_s", self.speed_m_s, positive=True))
        object.__setattr__(self, "start", _check("start", self.start, nonneg=True))
        object.__setattr__(self, "_spline", CubicSpline(d, h, bc_type="natural"))

    @classmethod
    def from_csv(cls, path: str | Path, speed_m_s: float, start: float = 0.0) -> ProfileRoad:
        """Read ``distance [m], height [m]`` rows (an optional header line is skipped).

        Raises
        ------
        ValueError
            Unreadable file or rows that are not two numbers.
        """
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise ValueError(f"cannot read profile {str(path)!r}: {exc.strerror}") from None
        rows = []
        for lineno, row in enumerate(csv.reader(text.splitlines()), 1):
            if not row or row[0].lstrip().startswith("#"):
                continue
            try:
                rows.append((float(row[0]), float(row[1])))
            except (ValueError, IndexError):
                if not rows and lineno == 1:
                    continue  # header
                raise ValueError(
                    f"{path}:{lineno}: expected 'distance_m,height_m', got {row!r}"
                ) from None
        if len(rows) < 2:
            raise ValueError(f"{path}: need at least 2 profile rows")
        arr = np.array(rows)
        return cls(arr[:, 0], arr[:, 1], speed_m_s=speed_m_s, start=start)

    @property
    def duration(self) -> float:
        """Time to drive the whole profile [s]."""
        return (self.distance[-1] - self.distance[0]) / self.speed_m_s

    @property
    def max_frequency(self) -> float:  # type: ignore[override]
        return self.speed_m_s / (2.0 * float(np.min(np.diff(self.distance))))

    def _x(self, t):
        t = np.asarray(t, dtype=float)
        x = self.distance[0] + self.speed_m_s * (t - self.start)
        return np.clip(x, self.distance[0], self.distance[-1]), t

    def displacement(self, t):
        x, t = self._x(t)
        return np.where(t >= self.start, self._spline(x), 0.0)

    def velocity(self, t):
        x, t = self._x(t)
        on = (t >= self.start) & (t <= self.start + self.duration)
        return np.where(on, self.speed_m_s * self._spline(x, 1), 0.0)

    def breakpoints(self, duration: float) -> np.ndarray:
        return _inside([self.start, self.start + self.duration], duration)

    def to_dict(self) -> dict:
        return {
            "kind": "csv",
            "samples": int(self.distance.size),
            "length_m": float(self.distance[-1] - self.distance[0]),
            "speed_m_s": self.speed_m_s,
            "start_s": self.start,
        }
