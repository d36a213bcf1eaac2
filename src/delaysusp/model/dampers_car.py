"""The quarter car with a damper model in place of its delayed damper, and its linearization.

:func:`nonlinear_quarter_car` assembles eq. (1) of Wang, Luo & Zhang (2023)
[1]_ with a :class:`~delaysusp.model.dampers_base.Damper` as a
:class:`~delaysusp.model.nonlinear.NonlinearDDE` (numpy and Python-float
right-hand sides); :func:`_small_motion_dde` builds the car linearised at
rest from the damper's Jacobians (:class:`~delaysusp.model.dampers_base.SmallMotion`),
the system the exact stability analysis and the Hopf points read. Where the
delay acts (``delay_on``): the module docstring of :mod:`delaysusp.model.dampers`.

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
"""

from __future__ import annotations

import numpy as np

from .dampers_base import _NP, _PY, Damper, DelayOn, SmallMotion
from .dde import LinearDDE
from .nonlinear import NonlinearDDE
from .outputs import OUTPUT_NAMES, STATE_NAMES
from .quarter_car import QuarterCar, quarter_car_dde

__all__ = ["DAMPER_OUTPUT_NAMES", "nonlinear_quarter_car"]

#: Outputs of :func:`nonlinear_quarter_car`: the quarter car's three, then the damper force [N].
DAMPER_OUTPUT_NAMES: tuple[str, ...] = (*OUTPUT_NAMES, "damper_force")


def _small_motion_dde(
    car: QuarterCar, damper: Damper, small: SmallMotion, delay_on: DelayOn
) -> LinearDDE:
    """The car with ``damper`` linearised at rest: eq. (1) of [1]_ with the damper's Jacobians.

    States ``(z1, z2, z1', z2', xi)``; with ``delay_on="force"`` the mechanics
    and the command read ``d, v`` of ``t - tau`` (the delayed matrix ``B``) and
    ``xi`` of ``t``; with ``"command"`` only the command reads ``t - tau``.
    """
    m1, m2 = car.unsprung_mass, car.sprung_mass
    k1, k2, c2 = car.tire_stiffness, car.suspension_stiffness, car.base_damping
    ni = len(damper.internal_names)
    n = 4 + ni
    eye = np.eye(n)
    Sd, Sv = eye[1] - eye[0], eye[3] - eye[2]  # d = z2 - z1, v = z2' - z1'
    Sxi = [eye[4 + k] for k in range(ni)]
    zero = np.zeros(n)
    cm = small.command
    seen = cm[0] * Sd + cm[1] * Sv + sum((cm[2 + k] * Sxi[k] for k in range(ni)), zero)
    if delay_on == "force":  # (now, delayed) rows of d_in, v_in, xi_k, c
        slots = [(zero, Sd), (zero, Sv), *[(r, zero) for r in Sxi]]
        c_xi = sum((cm[2 + k] * Sxi[k] for k in range(ni)), zero)
        slots.append((c_xi, cm[0] * Sd + cm[1] * Sv))
    else:
        slots = [(Sd, zero), (Sv, zero), *[(r, zero) for r in Sxi], (zero, seen)]
    now = np.array([s[0] for s in slots])  # (3 + ni, n)
    dly = np.array([s[1] for s in slots])
    F_now, F_del = small.force @ now, small.force @ dly
    A = np.zeros((n, n))
    B = np.zeros((n, n))
    A[0, 2] = A[1, 3] = 1.0
    A[2] = (k2 * Sd + c2 * Sv + F_now - k1 * eye[0]) / m1  # eq. (1), wheel
    B[2] = F_del / m1
    A[3] = (-k2 * Sd - c2 * Sv - F_now) / m2  # eq. (1), body
    B[3] = -F_del / m2
    if ni:
        A[4:] = small.rates @ now
        B[4:] = small.rates @ dly
    E = np.zeros((n, 1))
    E[2, 0] = k1 / m1
    C = np.array([A[3], Sd, k1 * eye[0], F_now])
    C_delayed = np.array([B[3], zero, zero, F_del])
    D = np.array([[0.0], [0.0], [-k1], [0.0]])
    return LinearDDE(
        A=A, B=B, E=E, C=C, C_delayed=C_delayed, D=D,
        state_names=(*STATE_NAMES, *damper.internal_names),
        input_names=("road_displacement",),
        output_names=DAMPER_OUTPUT_NAMES,
        description=f"quarter car, {damper.name} damper linearised at rest, delay on the {delay_on}",
    )  # fmt: skip


def nonlinear_quarter_car(
    car: QuarterCar, damper: Damper, *, delay_on: DelayOn = "force"
) -> NonlinearDDE:
    """The quarter car of eq. (1) of [1]_ with ``damper`` in place of its delayed ``c_r`` damper.

    Parameters
    ----------
    car : QuarterCar
        Masses, stiffnesses, base damping ``c2`` [SI]; its ``c_r`` is the
        controller's gain (the demanded force ``c_r v``).
    damper : Damper
        The adjustable damper's model.
    delay_on : {"force", "command"}
        Where the delay acts (:mod:`delaysusp.model.dampers`).

    Returns
    -------
    NonlinearDDE
        States ``(z1, z2, z1', z2')`` then ``damper.internal_names``; input the
        road ``q`` [m]; outputs :data:`DAMPER_OUTPUT_NAMES`; ``equilibrium``
        the rest state (a constant ``voltage``'s coil state ``u = V``);
        ``linearization`` the linear delay system at rest: for the linear
        family the paper's quarter car with ``c_r`` replaced by the damper's
        small-motion coefficient, for the smooth models (Bingham, Bouc--Wen,
        tanh) the car with the damper's analytic Jacobians at rest
        (:meth:`Damper.small_motion`) and its internal states; ``None`` for
        the semi-active band of the linear family's ``delay_on="command"``
        (not differentiable at rest);
        ``point_rhs`` the Python-float evaluation of the right-hand side.
    """
    if delay_on not in ("force", "command"):
        raise ValueError(f"delay_on must be 'force' or 'command', got {delay_on!r}")
    if not isinstance(damper, Damper):
        raise ValueError(f"damper must be a Damper model, got {damper!r}")
    m1, m2 = car.unsprung_mass, car.sprung_mass
    k1, k2, c2, cr = (
        car.tire_stiffness,
        car.suspension_stiffness,
        car.base_damping,
        car.adjustable_damping,
    )
    ni = len(damper.internal_names)
    on_force = delay_on == "force"

    def parts(x, xd, L):
        d, v = x[1] - x[0], x[3] - x[2]
        dd, vd = xd[1] - xd[0], xd[3] - xd[2]
        xi = [x[4 + k] for k in range(ni)]
        xid = [xd[4 + k] for k in range(ni)]
        if on_force:  # damper and controller on the motion of t - tau (their own states now)
            c = damper.command(dd, vd, xi, cr, L)
            F, dxi = damper.mechanics(dd, vd, xi, c, L)
        else:  # mechanics on the current motion; the controller saw the state of t - tau
            c = damper.command(dd, vd, xid, cr, L)
            F, dxi = damper.mechanics(d, v, xi, c, L)
        acc_body = (-k2 * d - c2 * v - F) / m2  # eq. (1), first line
        acc_wheel = (k2 * d + c2 * v + F - k1 * x[0]) / m1  # eq. (1), second line (without q)
        return d, F, acc_body, acc_wheel, dxi

    def rhs(x, xd, w):
        _, _, ab, aw, dxi = parts(x, xd, _NP)
        aw = aw + (k1 / m1) * w[0]
        return np.stack([x[2], x[3], aw, ab, *[np.broadcast_to(g, ab.shape) for g in dxi]])

    def outputs(x, xd, w):
        d, F, ab, _, _ = parts(x, xd, _NP)
        tire = k1 * (x[0] - w[0])
        return np.stack([np.broadcast_to(q, tire.shape) for q in (ab, d, tire, F)])

    def point_rhs(x, xd, w):
        _, _, ab, aw, dxi = parts(x, xd, _PY)
        return [x[2], x[3], aw + (k1 / m1) * w[0], ab, *dxi]

    lin = step = None
    c_lin = damper.linear_damping(delay_on)
    if c_lin is not None:
        lin = step = quarter_car_dde(car.with_adjustable_damping(c_lin))
    else:
        small = damper.small_motion()
        if small is not None:
            lin = _small_motion_dde(car, damper, small, delay_on)
    return NonlinearDDE(
        rhs=rhs,
        outputs=outputs,
        state_names=(*STATE_NAMES, *damper.internal_names),
        output_names=DAMPER_OUTPUT_NAMES,
        input_names=("road_displacement",),
        equilibrium=np.r_[np.zeros(4), np.asarray(damper.rest_internal(), float)],
        linearization=lin,
        label=f"quarter car, {damper.name} damper, delay on the {delay_on}",
        metadata={
            "car": car,
            "damper": damper,
            "delay_on": delay_on,
            # the integration step: the car's modes with c_r (or the damper's small-motion c)
            "step_system": step if step is not None else quarter_car_dde(car),
            "fastest_rate": damper.fastest_rate(car, delay_on),
        },
        point_rhs=point_rhs,
    )
