"""The linear-force dampers: the paper's delayed damper and its saturated variant.

:class:`LinearDamper` is the adjustable damper of eq. (1) of Wang, Luo & Zhang
(2023) [1]_, ``F = c_r v(t - tau)``; :class:`SaturatedDamper` clips that force
to ``+-F_max`` (issue 15's actuator limit). Both realise the demanded force
``F_d = c_r v`` as a semi-active damper: with ``delay_on="command"`` a demand
against the current velocity gives 0 (the passive band; the module docstring
of :mod:`delaysusp.model.dampers`).

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from .dampers_base import Damper, DelayOn, _check

__all__ = ["LinearDamper", "SaturatedDamper"]


@dataclass(frozen=True)
class LinearDamper(Damper):
    """The paper's adjustable damper, eq. (1) of [1]_: ``F = c_r v(t - tau)``.

    Parameters
    ----------
    adjustable_damping : float
        ``c_r`` [N*s/m], >= 0.

    With ``delay_on="command"`` the demand ``c_r v(t - tau)`` is realised in
    the passive band at the current ``v`` (:mod:`delaysusp.model.dampers`).
    """

    adjustable_damping: float = 800.0

    name: ClassVar[str] = "linear"
    units: ClassVar[dict[str, str]] = {"adjustable_damping": "N*s/m"}

    def __post_init__(self) -> None:
        object.__setattr__(
            self,
            "adjustable_damping",
            _check("adjustable_damping", self.adjustable_damping, nonneg=True, unit="N*s/m"),
        )

    def command(self, d, v, xi, cr, L):
        return self.adjustable_damping * v  # F_d = c_r v, eq. (1) of [1]_

    def _band(self, v, c, L):
        # semi-active: only c * v with c >= 0 (force of the sign of v); a demand against v gives 0
        return L.where(c * v > 0.0, c, 0.0 * c)

    def mechanics(self, d, v, xi, c, L):
        return self._band(v, c, L), ()

    def linear_damping(self, delay_on: DelayOn) -> float | None:
        return self.adjustable_damping if delay_on == "force" else None


@dataclass(frozen=True)
class SaturatedDamper(LinearDamper):
    """Linear delayed damper with force saturation: ``F = clip(c_r v(t - tau), -F_max, F_max)``.

    The issue-15 model (an actuator's force limit): the delayed force of the
    paper's damper, eq. (1) of [1]_, limited to ``+-F_max``; the base damping
    ``c2`` stays linear. No source table: ``F_max`` is the user's
    (``--force-limit``). For small motion (``|c_r v| < F_max``) it is the
    linear damper, whose exact stability analysis holds there.

    Parameters
    ----------
    adjustable_damping : float
        ``c_r`` [N*s/m], >= 0.
    force_limit : float
        ``F_max`` [N], > 0 (``inf``: no limit, the linear damper).
    """

    force_limit: float = 2000.0

    name: ClassVar[str] = "saturated"
    units: ClassVar[dict[str, str]] = {"adjustable_damping": "N*s/m", "force_limit": "N"}

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(
            self, "force_limit", _check("force_limit", self.force_limit, positive=True, unit="N")
        )

    def mechanics(self, d, v, xi, c, L):
        fmax = self.force_limit
        return L.clip(self._band(v, c, L), -fmax, fmax), ()
