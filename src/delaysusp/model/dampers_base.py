"""The interface every damper model implements, and the evaluators its formulas run on.

A damper model (:mod:`delaysusp.model.dampers`) is a frozen dataclass of
:class:`Damper`: its **command** (what the controller sets from the motion it
sees), its **mechanics** ``F = Phi(d_in, v_in, xi, c)`` with internal states
``xi' = psi(d_in, v_in, xi, c)``, and, for a smooth model, its Jacobians at
rest (:class:`SmallMotion`), from which
:func:`~delaysusp.model.dampers_car.nonlinear_quarter_car` builds the car's
linearization. Signs and the delay's placement: the module docstring of
:mod:`delaysusp.model.dampers`.

Two evaluators: each model's formulas are written once on scalars or numpy
arrays through a small namespace of functions (``_NP`` for numpy, vectorised
over trailing axes as :class:`~delaysusp.model.nonlinear.NonlinearDDE`
requires; ``_PY`` for Python floats, the fast point evaluation of
:func:`delaysusp.simulation.nonlinear.simulate_nonlinear`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from types import SimpleNamespace
from typing import ClassVar, Literal

import numpy as np

from .quarter_car import QuarterCar

__all__ = ["Damper", "SmallMotion", "DelayOn"]

DelayOn = Literal["force", "command"]


def _np_clip(x, lo, hi):
    return np.minimum(np.maximum(x, lo), hi)


def _py_clip(x, lo, hi):
    return min(max(x, lo), hi)


def _np_where(cond, a, b):
    return np.where(cond, a, b)


def _py_where(cond, a, b):
    return a if cond else b


#: The functions a model's formulas may call, for numpy arrays and for Python floats.
_NP = SimpleNamespace(
    tanh=np.tanh, exp=np.exp, clip=_np_clip, where=_np_where, abs=np.abs, sqrt=np.sqrt,
    maximum=np.maximum,
)  # fmt: skip
_PY = SimpleNamespace(
    tanh=math.tanh, exp=math.exp, clip=_py_clip, where=_py_where, abs=abs, sqrt=math.sqrt,
    maximum=max,
)  # fmt: skip


def _check(name: str, value, *, positive=False, nonneg=False, unit="") -> float:
    """A finite float, > 0 or >= 0 when asked; ``ValueError`` names the parameter and range."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
        raise ValueError(f"{name} must be a number [{unit}], got {value!r}")
    value = float(value)
    if not math.isfinite(value) and not (positive and value == math.inf):
        raise ValueError(f"{name} must be finite [{unit}], got {value!r}")
    if positive and not value > 0:
        raise ValueError(f"{name} must be > 0 [{unit}], got {value!r}")
    if nonneg and not value >= 0:
        raise ValueError(f"{name} must be >= 0 [{unit}], got {value!r}")
    return value


@dataclass(frozen=True, eq=False)
class SmallMotion:
    """A damper's Jacobians at rest (``d = v = 0``, ``xi`` = rest, command at rest).

    With the perturbations ``(d_in, v_in, xi, c)`` of the mechanics' inputs
    (travel [m], velocity [m/s], internal states, command) and
    ``(d_c, v_c, xi_c)`` of what the controller sees::

        F   ~ force . (d_in, v_in, xi, c)          [N]
        xi' ~ rates @ (d_in, v_in, xi, c)
        c   ~ command . (d_c, v_c, xi_c)

    Attributes
    ----------
    force : ndarray, shape (3 + ni,)
    rates : ndarray, shape (ni, 3 + ni)
    command : ndarray, shape (2 + ni,)
    """

    force: np.ndarray
    rates: np.ndarray
    command: np.ndarray


@dataclass(frozen=True)
class Damper:
    """Base of the damper models: the interface the quarter car's assembly reads.

    Subclasses define ``name``, ``internal_names`` (their extra states),
    ``internal_rest`` (their values at rest, or :meth:`rest_internal` when
    they depend on the parameters), :meth:`command`, :meth:`mechanics` and,
    when they have one, :meth:`linear_damping` (the linear family) or
    :meth:`small_motion` (the analytic Jacobians at rest of a smooth model,
    from which :func:`~delaysusp.model.dampers_car.nonlinear_quarter_car`
    builds its ``linearization``).
    """

    name: ClassVar[str] = "damper"
    internal_names: ClassVar[tuple[str, ...]] = ()
    internal_rest: ClassVar[tuple[float, ...]] = ()
    #: Units of the fields, for messages and ``to_dict``.
    units: ClassVar[dict[str, str]] = {}

    def command(self, d, v, xi, cr, L):
        """The controller's command from the state it sees (travel ``d``, velocity ``v``, ``xi``)."""
        raise NotImplementedError

    def mechanics(self, d, v, xi, c, L):
        """``(F, xi')``: force [N] and internal derivatives at motion ``(d, v)`` and command ``c``."""
        raise NotImplementedError

    def linear_damping(self, delay_on: DelayOn) -> float | None:
        """``c`` [N*s/m] of the small-motion delayed force ``c v(t - tau)``; ``None``: not linear."""
        return None

    def rest_internal(self) -> tuple[float, ...]:
        """The internal states at rest on a flat road (``internal_rest`` unless a model says)."""
        return tuple(self.internal_rest)

    def small_motion(self) -> SmallMotion | None:
        """The damper's first-order (Jacobian) part at rest; ``None``: not differentiable there."""
        return None

    def fastest_rate(self, car: QuarterCar, delay_on: DelayOn) -> float:
        """Largest rate [1/s] the damper adds beyond the car's modes (for the step); 0: none."""
        return 0.0

    def to_dict(self) -> dict:
        """Model name and parameters (SI units)."""
        return {"model": self.name, **asdict(self)}

    @classmethod
    def parameter_names(cls) -> tuple[str, ...]:
        """The fields settable by ``--damper-param NAME=VALUE``."""
        return tuple(f.name for f in fields(cls))


def _relative_mass(car: QuarterCar) -> float:
    """``m1 m2 / (m1 + m2)`` [kg]: the mass a force between body and wheel accelerates apart."""
    m1, m2 = car.unsprung_mass, car.sprung_mass
    return m1 * m2 / (m1 + m2)


def _smooth_sign(v, scale, L):
    # sign(v) ~ tanh(v / scale): C-infinity, so RK4 keeps its order; |error| < 0.04 for |v| > 2 scale
    return L.tanh(v / scale)
