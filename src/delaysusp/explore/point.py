"""What the explorer computed at one point: the verdict, roots, ride, comfort and response.

A plain record (:class:`PointResult`) that :meth:`~.state.ExploreState.evaluate`
fills part by part and the page (:mod:`.app`) shows.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..analysis.response import FrequencyResponse
from ..analysis.roots import CharacteristicRoots
from ..analysis.stability import StabilityAnalysis

__all__ = ["PointResult"]


@dataclass
class PointResult:
    """Everything computed at the current point.

    Attributes
    ----------
    stability : StabilityAnalysis or None
        The exact delay analysis of the model up to ``tau_max``.
    stable : bool or None
        Whether the model is stable at ``tau`` (no root with ``Re s > 0``).
    unstable_roots : int or None
        Roots with ``Re s > 0`` at ``tau`` (with conjugates), from the exact analysis.
    roots : CharacteristicRoots or None
    simulation : SimulationResult or SystemResult or None
    comfort : dict of str -> float
        ISO 2631-1 weighted RMS ``a_w`` of each acceleration output [m/s^2 or rad/s^2]
        (empty when the run diverged).
    comfort_weighting : dict of str -> str
    point_vtv : float or None
        Point vibration total value [m/s^2] (vehicle presets).
    response : FrequencyResponse or None
    errors : dict of str -> str
        Part -> the message of a computation that failed (the rest is still shown).
    seconds : dict of str -> float
        Wall time of each part [s].
    """

    stability: StabilityAnalysis | None = None
    stable: bool | None = None
    unstable_roots: int | None = None
    roots: CharacteristicRoots | None = None
    simulation: Any = None
    comfort: dict[str, float] = field(default_factory=dict)
    comfort_weighting: dict[str, str] = field(default_factory=dict)
    point_vtv: float | None = None
    response: FrequencyResponse | None = None
    errors: dict[str, str] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)

    @property
    def critical_delay(self) -> float | None:
        """Smallest delay [s] at which the model becomes unstable (None: none up to tau_max)."""
        return None if self.stability is None else self.stability.critical_delay

    @property
    def verdict(self) -> str:
        """``stable``, ``unstable`` or ``unknown`` (the analysis failed)."""
        if self.stable is None:
            return "unknown"
        return "stable" if self.stable else "unstable"

    def to_dict(self) -> dict:
        """JSON-ready summary (what the page writes as text)."""
        sim = self.simulation
        return {
            "verdict": self.verdict,
            "unstable_roots": self.unstable_roots,
            "critical_delay": self.critical_delay,
            "stable_delay_intervals": (
                None
                if self.stability is None
                else [list(iv) for iv in self.stability.stable_delay_intervals]
            ),
            "roots": None if self.roots is None else self.roots.to_dict(),
            "diverged": None if sim is None else bool(sim.diverged),
            "weighted_rms": dict(self.comfort),
            "point_vtv": self.point_vtv,
            "errors": dict(self.errors),
            "seconds": dict(self.seconds),
        }
