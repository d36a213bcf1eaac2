"""The record of one run of a nonlinear delay system (:func:`~delaysusp.simulation.nonlinear.simulate_nonlinear`).

:class:`NonlinearSimulation` holds the uniform samples of the states and
outputs of a :class:`~delaysusp.model.nonlinear.NonlinearDDE` run, their RMS
and peak values, and whether and when the run diverged; ``to_dict`` gives
the JSON summary. It computes nothing of the run.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["NonlinearSimulation"]


@dataclass(frozen=True, eq=False)
class NonlinearSimulation:
    """One run of a :class:`~delaysusp.model.nonlinear.NonlinearDDE`.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Uniform sample times ``k dt`` [s] of the valid solution (empty without series).
    states : ndarray, shape (n, N)
        States at ``t`` [SI].
    outputs : ndarray, shape (p, N)
        Outputs at ``t`` (right limits at input jumps) [SI].
    output_names, state_names : tuple of str
    rms, peak : dict of str -> float
        ``sqrt((1/T) int_0^T y^2 dt)`` and ``max |y|`` per output over the valid window.
    diverged : bool
        A state became non-finite or exceeded ``state_bound``.
    diverged_at : float or None
        When [s].
    dt : float
        Uniform step [s].
    delay : float
        ``tau`` [s].
    duration : float
        Requested duration [s].
    steps : int
        RK4 steps completed.
    road_displacement : ndarray, shape (N,)
        The road input at ``t`` [m] (zeros on a flat road).
    """

    t: np.ndarray
    states: np.ndarray
    outputs: np.ndarray
    output_names: tuple[str, ...]
    state_names: tuple[str, ...]
    rms: dict[str, float]
    peak: dict[str, float]
    diverged: bool
    diverged_at: float | None
    dt: float
    delay: float
    duration: float
    steps: int
    road_displacement: np.ndarray

    @property
    def t_end(self) -> float:
        """End of the valid solution [s]."""
        return self.diverged_at if self.diverged_at is not None else self.duration

    def signal(self, name: str) -> np.ndarray:
        """One output or state series by name."""
        if name in self.output_names:
            return self.outputs[self.output_names.index(name)]
        if name in self.state_names:
            return self.states[self.state_names.index(name)]
        raise ValueError(
            f"no signal {name!r}; outputs: {', '.join(self.output_names)}; "
            f"states: {', '.join(self.state_names)}"
        )

    def to_dict(self, series: bool = False) -> dict:
        """JSON-ready summary; ``series=True`` adds ``t``, the outputs and states."""
        out = {
            "tau_s": self.delay,
            "duration_s": self.duration,
            "dt_s": self.dt,
            "steps": self.steps,
            "rms": dict(self.rms),
            "peak": dict(self.peak),
            "diverged": self.diverged,
            "diverged_at": self.diverged_at,
        }
        if series:
            out["t"] = self.t.tolist()
            out["signals"] = {
                **{k: v.tolist() for k, v in zip(self.output_names, self.outputs, strict=True)},
                **{k: v.tolist() for k, v in zip(self.state_names, self.states, strict=True)},
            }
        return out
