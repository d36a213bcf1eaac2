"""A measured road profile (distance [m], height [m]) driven at constant speed."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .base import DrivenRoad, check_number, times_inside

__all__ = ["ProfileRoad"]


@dataclass(frozen=True, eq=False)
class ProfileRoad(DrivenRoad):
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
        object.__setattr__(
            self, "speed_m_s", check_number("speed_m_s", self.speed_m_s, positive=True)
        )
        object.__setattr__(self, "start", check_number("start", self.start, nonneg=True))
        object.__setattr__(self, "_spline", CubicSpline(d, h, bc_type="natural"))

    @classmethod
    def from_csv(cls, path: str | Path, speed_m_s: float, start: float = 0.0) -> ProfileRoad:
        """Read ``distance [m], height [m]`` rows (an optional header line is skipped).

        Every row has exactly two columns: a third one (a speed, a second
        height, a trailing comma) is an error naming its line, not a column
        silently dropped. Blank lines and ``#`` comments are skipped.

        Raises
        ------
        ValueError
            Unreadable file, or a row that is not two numbers (``path:line:``).
        """
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise ValueError(f"cannot read profile {str(path)!r}: {exc.strerror}") from None
        except UnicodeDecodeError:
            raise ValueError(f"profile {str(path)!r} is not UTF-8 text") from None
        rows = []
        seen_line = False
        for lineno, row in enumerate(csv.reader(text.splitlines()), 1):
            if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
                continue
            first, seen_line = not seen_line, True
            if len(row) != 2:
                raise ValueError(
                    f"{path}:{lineno}: expected 2 columns 'distance_m,height_m', "
                    f"got {len(row)}: {row!r}"
                )
            try:
                rows.append((float(row[0]), float(row[1])))
            except ValueError:
                if first:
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
        return times_inside([self.start, self.start + self.duration], duration)

    def to_dict(self) -> dict:
        return {
            "kind": "csv",
            "samples": int(self.distance.size),
            "length_m": float(self.distance[-1] - self.distance[0]),
            "speed_m_s": self.speed_m_s,
            "start_s": self.start,
        }
