"""Random road of ISO 8608 classes A-H by harmonic superposition (ISO 8608:2016)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .base import ISO8608_GD_N0, DrivenRoad, RoadClass, check_number, times_inside

__all__ = ["ISO8608Road"]


def _smoothstep(u):
    """Quintic ramp 0 -> 1 on [0, 1], C2 at both ends."""
    u = np.clip(u, 0.0, 1.0)
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u))


def _dsmoothstep(u):
    inside = (u > 0) & (u < 1)
    u = np.clip(u, 0.0, 1.0)
    return np.where(inside, 30.0 * u * u * (1.0 - u) ** 2, 0.0)


@dataclass(frozen=True)
class ISO8608Road(DrivenRoad):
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
        object.__setattr__(
            self, "speed_m_s", check_number("speed_m_s", self.speed_m_s, positive=True)
        )
        object.__setattr__(self, "n_min", check_number("n_min", self.n_min, positive=True))
        object.__setattr__(self, "n_max", check_number("n_max", self.n_max, positive=True))
        object.__setattr__(
            self, "ramp_time", check_number("ramp_time", self.ramp_time, nonneg=True)
        )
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
        return times_inside([self.ramp_time], duration)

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
