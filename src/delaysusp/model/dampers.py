"""Damper force models in place of the paper's linear delayed damper, and the quarter car they make.

The paper's car (eq. 1 of Wang, Luo & Zhang 2023 [1]_) has the base damping
``c2 (z2' - z1')`` and the adjustable damper's delayed force
``F(t) = c_r v(t - tau)``, ``v = z2' - z1'`` [m/s], ``d = z2 - z1`` [m]
(suspension travel, positive in extension). Here ``F`` comes from a damper
model; ``c2`` stays linear and undelayed in every case::

    m2 z2'' = -k2 d - c2 v - F          (F pushes the body down ...)
    m1 z1'' =  k2 d + c2 v + F - k1 (z1 - q)   (... and the wheel up)

Every damper is described by the same three pieces (the names of the code):

* its **command** ``c`` [N or V], set by the controller from the state the
  controller sees. The controller is the paper's: it demands the force
  ``F_d = c_r v`` of the car's adjustable damping ``c_r``; a magnetorheological
  (MR) damper cannot take a force demand, so its command is a voltage (see
  each model);
* its **mechanics** ``F = Phi(d_in, v_in, xi, c)`` with internal states ``xi``
  (Bouc--Wen's evolutionary variable and inner displacement, the coil's
  filtered voltage) obeying ``xi' = psi(d_in, v_in, xi, c)``;
* where the delay ``tau`` acts, ``delay_on``:

  ``"force"`` (default)
      The damper and its controller run on the motion of ``t - tau``:
      ``d_in = d(t - tau)``, ``v_in = v(t - tau)``, ``c = c(x(t - tau))``, so
      ``xi(t)`` and ``F(t)`` are those of an undelayed damper at ``t - tau``
      (from a past at rest): the model's force, delayed. For the linear damper
      this is eq. (1) of [1]_ exactly.
  ``"command"``
      The mechanics act on the current motion, ``d_in = d(t)``, ``v_in = v(t)``,
      and only the command is delayed, ``c = c(x(t - tau))``: the controller
      samples, computes and sends late, the fluid responds at once.

  For the linear-force family (:class:`LinearDamper`, :class:`SaturatedDamper`)
  the command is the demanded force ``F_d = c_r v(t - tau)`` and the mechanics
  are a semi-active damper: the force it can give at velocity ``v_in`` is
  ``c v_in`` with ``c >= 0``, so ``F = F_d`` if ``F_d v_in > 0``, else 0 (the
  passive band). With ``delay_on="force"`` the band never acts
  (``F_d v_in = c_r v(t - tau)^2 >= 0``) and the damper is the paper's; with
  ``"command"`` it is the existing semi-active clipping of
  :mod:`delaysusp.model.control_laws` (``ConstantDamping(cr, c_min=0,
  c_max=inf, semiactive=True)``, kernel law ``PASSIVE``, demand of
  ``t - tau``, band at the current ``v``), which the tests compare against.
  The saturated damper clips either to ``+-F_max`` after that.

Equilibrium: the state ``x = 0`` is the static equilibrium; constant force
offsets of a model (Bingham's ``f0``, Bouc--Wen's accumulator preload
``k1 x0``) are part of the static load the springs carry and are left out of
the dynamic force (each model says so).

Modules: the interface and the evaluators the formulas run on
(:mod:`~delaysusp.model.dampers_base`), the linear-force dampers
(:mod:`~delaysusp.model.dampers_linear`), the MR models
(:mod:`~delaysusp.model.dampers_mr`), the assembly into the quarter car
(:mod:`~delaysusp.model.dampers_car`); this module names them
(:data:`DAMPER_MODELS`, :func:`make_damper`) and re-exports them.

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
.. [2] Stanway R., Sproston J. L., Stevens N. G. "Non-linear modelling of an
   electro-rheological vibration damper". J. Electrostatics 20(2): 167-184, 1987.
   DOI 10.1016/0304-3886(87)90056-8
.. [3] Spencer B. F., Dyke S. J., Sain M. K., Carlson J. D. "Phenomenological
   model for magnetorheological dampers". J. Eng. Mech. 123(3): 230-238, 1997.
   DOI 10.1061/(ASCE)0733-9399(1997)123:3(230)
.. [4] Dyke S. J., Spencer B. F., Sain M. K., Carlson J. D. "Modeling and
   control of magnetorheological dampers for seismic response reduction".
   Smart Mater. Struct. 5(5): 565-575, 1996. DOI 10.1088/0964-1726/5/5/006
.. [5] Kwok N. M., Ha Q. P., Nguyen T. H., Li J., Samali B. "A novel
   hysteretic model for magnetorheological fluid dampers and parameter
   identification using particle swarm optimization". Sensors and Actuators
   A 132(2): 441-451, 2006. DOI 10.1016/j.sna.2006.03.015
"""

from __future__ import annotations

from .dampers_base import _NP as _NP  # re-exported: the evaluators
from .dampers_base import _PY as _PY
from .dampers_base import Damper, DelayOn, SmallMotion
from .dampers_car import DAMPER_OUTPUT_NAMES, nonlinear_quarter_car
from .dampers_linear import LinearDamper, SaturatedDamper
from .dampers_mr import BinghamDamper, BoucWenDamper, TanhDamper
from .quarter_car import QuarterCar

__all__ = [
    "Damper",
    "SmallMotion",
    "LinearDamper",
    "SaturatedDamper",
    "BinghamDamper",
    "BoucWenDamper",
    "TanhDamper",
    "DelayOn",
    "DAMPER_MODELS",
    "DEFAULT_FORCE_LIMIT",
    "DAMPER_OUTPUT_NAMES",
    "nonlinear_quarter_car",
    "make_damper",
]

#: Largest force F_max [N] of the saturated damper where none is given (``limitcycle``'s
#: default, the report's case): the order of a passenger-car MR damper's largest force
#: (Spencer et al. 1997: about 1.5 kN at 1.5 A for their prototype); 2000 N is issue 15's
#: example.
DEFAULT_FORCE_LIMIT = 2000.0

#: Model name (``--damper-model``) -> class.
DAMPER_MODELS: dict[str, type[Damper]] = {
    "linear": LinearDamper,
    "saturated": SaturatedDamper,
    "bingham": BinghamDamper,
    "bouc-wen": BoucWenDamper,
    "tanh": TanhDamper,
}


def make_damper(model: str, car: QuarterCar | None = None, **params) -> Damper:
    """The damper ``model`` with ``params``; the linear family takes ``c_r`` from ``car``.

    Raises
    ------
    ValueError
        Unknown model or parameter name, or a value out of range (one line).
    """
    try:
        cls = DAMPER_MODELS[model]
    except KeyError:
        raise ValueError(
            f"unknown damper model {model!r}; known: {', '.join(DAMPER_MODELS)}"
        ) from None
    allowed = cls.parameter_names()
    unknown = [k for k in params if k not in allowed]
    if unknown:
        raise ValueError(
            f"{model} damper has no parameter {unknown[0]!r}; its parameters: {', '.join(allowed)}"
        )
    if car is not None and "adjustable_damping" in allowed:
        params.setdefault("adjustable_damping", car.adjustable_damping)
    return cls(**params)
