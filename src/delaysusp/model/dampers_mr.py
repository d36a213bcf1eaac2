"""The magnetorheological (MR) damper models: Bingham, modified Bouc--Wen and hyperbolic tangent.

* :class:`BinghamDamper`: viscous plus Coulomb friction, Stanway, Sproston &
  Stevens (1987) [2]_, fixed field (no command).
* :class:`BoucWenDamper`: the modified Bouc--Wen model of Spencer, Dyke, Sain
  & Carlson (1997) [3]_, eqs. (8)-(12), its internal states the inner
  displacement, the evolutionary variable and the coil voltage.
* :class:`TanhDamper`: the hyperbolic-tangent model of Kwok et al. (2006) [5]_
  with the voltage dependence of [3]_.

The voltage-driven models share :class:`_MRDamper`: the command (a constant
voltage or the clipped-optimal law of Dyke et al. 1996 [4]_) and the coil's
first-order lag ``u' = -eta (u - v_cmd)`` of [3]_. Each model's defaults and
where they come from (or could not be checked) are in its docstring.

References
----------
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

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .dampers_base import Damper, DelayOn, SmallMotion, _check, _relative_mass, _smooth_sign
from .quarter_car import QuarterCar

__all__ = ["BinghamDamper", "BoucWenDamper", "TanhDamper"]


@dataclass(frozen=True)
class BinghamDamper(Damper):
    """Bingham plastic damper, Stanway, Sproston & Stevens (1987) [2]_: ``F = c0 v + f_c sgn(v) + f0``.

    A viscous term plus a Coulomb (yield) friction. The sign is smoothed,
    ``sgn(v) ~ tanh(v / v_s)`` with ``v_s`` = ``smoothing_velocity`` (0.01 m/s by
    default: the force reaches 96 % of ``f_c`` at 2 ``v_s``), so that the
    right-hand side stays smooth and the fixed-step RK4 keeps its order; the
    switch is not integrated as an event. ``f0`` (an offset from the
    accumulator) is part of the static equilibrium and left out.

    A fixed-field device: no command (the car's ``c_r`` is not used). With
    ``delay_on="force"`` its force is that of ``v(t - tau)``; with
    ``"command"`` there is no command to delay and it is the undelayed damper.

    Parameters
    ----------
    viscous_damping : float
        ``c0`` [N*s/m], >= 0. Default 5000 N*s/m (50 N*s/cm).
    yield_force : float
        ``f_c`` [N], >= 0. Default 670 N.
    smoothing_velocity : float
        ``v_s`` [m/s], > 0.

    Notes
    -----
    The defaults are the Bingham fit to the MR damper of Spencer et al.
    (1997) [3]_ at 1.5 V as recalled from its Fig. 3 (``f_c = 670`` N,
    ``c0 = 50`` N*s/cm, ``f0 = -95`` N). **Not verified**: no stored public
    source found (December 2026 search) prints them; the same search as for
    :class:`BoucWenDamper`. Stanway et al. fitted the model to an
    electrorheological damper, whose table is not reproduced.
    """

    viscous_damping: float = 5000.0
    yield_force: float = 670.0
    smoothing_velocity: float = 0.01

    name: ClassVar[str] = "bingham"
    units: ClassVar[dict[str, str]] = {
        "viscous_damping": "N*s/m", "yield_force": "N", "smoothing_velocity": "m/s",
    }  # fmt: skip

    def __post_init__(self) -> None:
        for f, kind in (
            ("viscous_damping", "nonneg"),
            ("yield_force", "nonneg"),
            ("smoothing_velocity", "positive"),
        ):
            object.__setattr__(
                self, f, _check(f, getattr(self, f), unit=self.units[f], **{kind: True})
            )

    def command(self, d, v, xi, cr, L):
        return 0.0 * v

    def mechanics(self, d, v, xi, c, L):
        # [2]: F = c0 v + f_c sgn(v) (+ f0, static)
        return self.viscous_damping * v + self.yield_force * _smooth_sign(
            v, self.smoothing_velocity, L
        ), ()

    def small_motion(self) -> SmallMotion:
        # dF/dv at 0 = c0 + f_c / v_s (d tanh(v / v_s) / dv = 1 / v_s); no state, no command
        slope = self.viscous_damping + self.yield_force / self.smoothing_velocity
        return SmallMotion(np.array([0.0, slope, 0.0]), np.zeros((0, 3)), np.zeros(2))

    def fastest_rate(self, car: QuarterCar, delay_on: DelayOn) -> float:
        if delay_on == "force":
            return 0.0  # the force follows v(t - tau): no stiff undelayed loop
        slope = self.viscous_damping + self.yield_force / self.smoothing_velocity  # dF/dv at 0
        return slope / _relative_mass(car)


@dataclass(frozen=True)
class _MRDamper(Damper):
    """What the voltage-driven MR models share: the command and its first-order dynamics.

    The command is a voltage ``v_cmd`` [V]: a constant ``voltage`` when given,
    else the clipped-optimal law of Dyke, Spencer, Sain & Carlson (1996) [4]_
    with the paper's demand ``F_d = c_r v``: ``v_cmd = V_max H((F_d - F) F)``
    from the travel, velocity and damper force the controller sees. The
    Heaviside is smoothed, ``H(s) ~ tanh(max(s, 0) / F_s^2)`` with
    ``F_s`` = ``switch_force`` (100 N by default; continuous, 0 for ``s <= 0``, so that rest is
    an equilibrium at zero voltage; its kink at ``s = 0`` is filtered by the coil lag). The coil's voltage follows the command with
    the first-order lag of Spencer et al. (1997) [3]_, ``u' = -eta (u - v_cmd)``.

    Parameters (shared): ``max_voltage`` ``V_max`` [V] (2.25 V, the top of the
    range of [3]_), ``voltage`` [V] in ``[0, V_max]`` or ``None`` (the
    clipped-optimal law), ``switch_force`` ``F_s`` [N], ``eta`` [1/s] (190, Table 1 of [3]_).
    """

    max_voltage: float = 2.25
    voltage: float | None = None
    switch_force: float = 100.0
    eta: float = 190.0

    def _check_common(self) -> None:
        object.__setattr__(
            self, "max_voltage", _check("max_voltage", self.max_voltage, positive=True, unit="V")
        )
        if self.voltage is not None:
            v = _check("voltage", self.voltage, nonneg=True, unit="V")
            if v > self.max_voltage:
                raise ValueError(
                    f"voltage must be in [0, max_voltage = {self.max_voltage:g}] [V], got {v!r}"
                )
            object.__setattr__(self, "voltage", v)
        object.__setattr__(
            self, "switch_force", _check("switch_force", self.switch_force, positive=True, unit="N")
        )
        object.__setattr__(self, "eta", _check("eta", self.eta, positive=True, unit="1/s"))

    def force(self, d, v, xi, L):
        """The damper force [N] at travel ``d``, velocity ``v`` and internal states ``xi``."""
        raise NotImplementedError

    def rest_voltage(self) -> float:
        """The coil's voltage at rest [V]: the constant ``voltage``, else 0 (the law's output at rest)."""
        return 0.0 if self.voltage is None else self.voltage

    def _command_small_motion(self, ni: int) -> np.ndarray:
        # the clipped-optimal command is V_max tanh(max(s, 0) / F_s^2) with s = (c_r v - F) F
        # quadratic in the motion: its first-order part at rest is 0; a constant voltage too
        return np.zeros(2 + ni)

    def command(self, d, v, xi, cr, L):
        if self.voltage is not None:
            return 0.0 * v + self.voltage
        F = self.force(d, v, xi, L)
        s = (cr * v - F) * F  # [4]: v_cmd = V_max H((f_c - f) f), f_c the demanded force
        # H(s) ~ tanh(max(s, 0) / F_s^2): 0 for s <= 0 (so rest is an equilibrium), continuous
        return self.max_voltage * L.tanh(L.maximum(s, 0.0 * s) / self.switch_force**2)


@dataclass(frozen=True)
class BoucWenDamper(_MRDamper):
    """Modified Bouc--Wen MR damper of Spencer, Dyke, Sain & Carlson (1997) [3]_, eqs. (8)-(10).

    With ``x`` the damper's extension (the suspension travel ``d``)::

        F  = c1 y' + k1 x                                   (offset -k1 x0: static)
        y' = (alpha z + c0 x' + k0 (x - y)) / (c0 + c1)
        z' = -gamma |x' - y'| z |z|^(n-1) - beta (x' - y') |z|^n + A (x' - y')
        alpha = alpha_a + alpha_b u,  c1 = c1a + c1b u,  c0 = c0a + c0b u
        u' = -eta (u - v_cmd)

    Internal states ``(y, z, u)`` [m, m, V], all zero at rest.

    Parameters
    ----------
    c0a, c0b, c1a, c1b : float
        Viscous coefficients [N*s/m] and their slopes per volt [N*s/(m*V)].
    k0, k1 : float
        Stiffnesses [N/m].
    alpha_a, alpha_b : float
        Evolutionary-variable gain [N/m] and its slope [N/(m*V)].
    gamma, beta : float
        Hysteresis shape [1/m^n]; ``A`` [1]; ``n`` [1] (>= 1).
    eta, max_voltage, voltage, switch_force
        Command dynamics and law (:class:`_MRDamper`).

    Notes
    -----
    The defaults are Table 1 of [3]_ (its units N, cm, s converted to SI):
    ``c0a = 21.0 N s/cm, c0b = 3.50 N s/(cm V), k0 = 46.9 N/cm, c1a = 283 N s/cm,
    c1b = 2.95 N s/(cm V), k1 = 5.00 N/cm, x0 = 14.3 cm, alpha_a = 140 N/cm,
    alpha_b = 695 N/(cm V), gamma = beta = 363 cm^-2, A = 301, n = 2, eta = 190 s^-1``,
    as reproduced throughout the MR-damper literature. **Not verified
    against the paper**: the stored public sources searched for this (web
    pages, documentation, code and issue corpora, December 2026) hold the
    opening of a preprint of [3]_ ("To appear in the ASCE Journal of
    Engineering Mechanics", a scribd copy) but not its Table 1, and no
    repository quoting Table 1; the Python and MATLAB implementations of the
    model found there use other, separately identified parameter sets (e.g.
    ``c0a = 784 N s/m``, ``A = 58``), not this table. No digitised points of
    a figure of [3]_ were found either, so no loop is compared with the
    paper; the tests compare the model with an independent transcription of
    its equations. The damper is a
    3 kN device; its hysteresis is stiff (``dz'/dz`` about
    ``2 (gamma + beta) z_max |x'|``, ``z_max = (A / (gamma + beta))^(1/n)`` =
    6.4 mm: 4.7e4 1/s at 0.5 m/s), which sets the integration step
    (:meth:`fastest_rate`).
    """

    c0a: float = 2100.0
    c0b: float = 350.0
    k0: float = 4690.0
    c1a: float = 28300.0
    c1b: float = 295.0
    k1: float = 500.0
    alpha_a: float = 14000.0
    alpha_b: float = 69500.0
    gamma: float = 3.63e6
    beta: float = 3.63e6
    A: float = 301.0
    n: float = 2.0
    #: Relative velocity [m/s] the default step is made for (faster motion: pass a smaller dt).
    reference_velocity: float = 0.5

    name: ClassVar[str] = "bouc-wen"
    internal_names: ClassVar[tuple[str, ...]] = ("bw_y", "bw_z", "bw_u")
    internal_rest: ClassVar[tuple[float, ...]] = (0.0, 0.0, 0.0)
    units: ClassVar[dict[str, str]] = {
        "c0a": "N*s/m", "c0b": "N*s/(m*V)", "k0": "N/m", "c1a": "N*s/m", "c1b": "N*s/(m*V)",
        "k1": "N/m", "alpha_a": "N/m", "alpha_b": "N/(m*V)", "gamma": "1/m^n", "beta": "1/m^n",
        "A": "1", "n": "1", "reference_velocity": "m/s",
    }  # fmt: skip

    def __post_init__(self) -> None:
        for f in ("c0a", "c0b", "k0", "c1b", "k1", "alpha_a", "alpha_b", "gamma", "beta", "A"):
            object.__setattr__(
                self, f, _check(f, getattr(self, f), nonneg=True, unit=self.units[f])
            )
        object.__setattr__(self, "c1a", _check("c1a", self.c1a, positive=True, unit="N*s/m"))
        n = _check("n", self.n, positive=True, unit="1")
        if n < 1:
            raise ValueError(f"n must be >= 1, got {n!r}")
        object.__setattr__(self, "n", n)
        object.__setattr__(
            self,
            "reference_velocity",
            _check("reference_velocity", self.reference_velocity, positive=True, unit="m/s"),
        )
        self._check_common()

    def _rates(self, x, v, xi, L):
        y, z, u = xi
        alpha = self.alpha_a + self.alpha_b * u  # [3] eq. (9)
        c1 = self.c1a + self.c1b * u  # [3] eq. (10)
        c0 = self.c0a + self.c0b * u  # [3] eq. (11)
        dy = (alpha * z + c0 * v + self.k0 * (x - y)) / (c0 + c1)  # [3] eq. (8b)
        r = v - dy
        az = L.abs(z)
        if self.n == 2.0:
            zn1, zn = az, z * z
        else:
            zn1, zn = az ** (self.n - 1.0), az**self.n
        dz = -self.gamma * L.abs(r) * z * zn1 - self.beta * r * zn + self.A * r  # [3] eq. (8c)
        return c1, dy, dz

    def rest_internal(self) -> tuple[float, ...]:
        return (0.0, 0.0, self.rest_voltage())

    def small_motion(self) -> SmallMotion:
        """Jacobians of eqs. (8)-(12) of [3]_ at rest (``y = z = 0``, ``u = u0``).

        ``y' ~ (alpha z + c0 x' + k0 (x - y)) / (c0 + c1)`` (its ``u`` derivative
        multiplies the numerator, 0 at rest); the ``gamma``, ``beta`` terms of
        ``z'`` are of order ``|r| |z|^n``, ``n >= 1``: ``z' ~ A (x' - y')``;
        ``F ~ c1 y' + k1 x``; ``u' = -eta (u - c)``.
        """
        u0 = self.rest_voltage()
        alpha = self.alpha_a + self.alpha_b * u0
        c1 = self.c1a + self.c1b * u0
        c0 = self.c0a + self.c0b * u0
        # columns: d, v, y, z, u, c
        dy = np.array([self.k0, c0, -self.k0, alpha, 0.0, 0.0]) / (c0 + c1)
        dz = self.A * (np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0]) - dy)
        du = np.array([0.0, 0.0, 0.0, 0.0, -self.eta, self.eta])
        force = c1 * dy + np.array([self.k1, 0.0, 0.0, 0.0, 0.0, 0.0])
        return SmallMotion(force, np.stack([dy, dz, du]), self._command_small_motion(3))

    def force(self, d, v, xi, L):
        c1, dy, _ = self._rates(d, v, xi, L)
        return c1 * dy + self.k1 * d  # [3] eq. (8a) without the static -k1 x0

    def mechanics(self, d, v, xi, c, L):
        c1, dy, dz = self._rates(d, v, xi, L)
        du = -self.eta * (xi[2] - c)  # [3] eq. (12)
        return c1 * dy + self.k1 * d, (dy, dz, du)

    def fastest_rate(self, car: QuarterCar, delay_on: DelayOn) -> float:
        zmax = (self.A / max(self.gamma + self.beta, 1e-300)) ** (1.0 / self.n)
        hysteresis = (
            self.n * (self.gamma + self.beta) * zmax ** (self.n - 1.0) * self.reference_velocity
        )
        # y' has the rate (k0 + alpha dz/dy-coupling) / (c0 + c1); the hysteresis dominates
        return max(hysteresis, self.eta)


@dataclass(frozen=True)
class TanhDamper(_MRDamper):
    """Hyperbolic-tangent MR damper of Kwok, Ha, Nguyen, Li & Samali (2006) [5]_.

    ``F = c x' + k x + alpha tanh(b x' + delta sgn(x))`` (``+ f0``: static),
    with the voltage dependence ``alpha = alpha_a + alpha_b u``,
    ``c = c_a + c_b u`` in the form of Spencer et al. [3]_ and the same coil
    lag ``u' = -eta (u - v_cmd)`` (internal state ``u`` [V]). ``sgn(x)`` is
    smoothed, ``tanh(x / x_s)``, ``x_s`` = ``smoothing_travel``.

    Parameters
    ----------
    c_a, c_b : float
        Viscous coefficient [N*s/m] and its slope [N*s/(m*V)].
    k : float
        Stiffness [N/m].
    alpha_a, alpha_b : float
        Hysteretic force [N] and its slope [N/V].
    b : float
        Velocity scale of the tanh [s/m] (Kwok's ``beta``), > 0.
    delta : float
        Hysteresis width [1] (Kwok's ``delta``), >= 0.
    smoothing_travel : float
        ``x_s`` [m], > 0.

    Notes
    -----
    The form is Kwok et al.'s [5]_. Their identified parameters (for their
    own damper, at fixed currents) are not reproduced: the stored public
    sources (December 2026 search) hold the abstract of their preprint, not
    its tables or figures, and no implementation quoting them. The defaults are instead fitted in this project (least
    squares, ``scipy.optimize.least_squares``) to the modified Bouc--Wen
    damper of [3]_ at its Table 1 (:class:`BoucWenDamper`) over the steady
    loops of its test motion, a 2.5 Hz, 1.5 cm sine, at 0, 0.75, 1.5 and
    2.25 V (``u = V``): RMS misfit 14, 29, 21 and 32 N for peak forces of 551,
    912, 1269 and 1620 N (the tests check it). So ``tanh`` is a smooth,
    cheaper stand-in for that damper, not Kwok's.
    """

    c_a: float = 1810.0
    c_b: float = 337.0
    k: float = 4230.0
    alpha_a: float = 115.0
    alpha_b: float = 399.0
    b: float = 37.9
    delta: float = 0.0481
    smoothing_travel: float = 1e-3

    name: ClassVar[str] = "tanh"
    internal_names: ClassVar[tuple[str, ...]] = ("tanh_u",)
    internal_rest: ClassVar[tuple[float, ...]] = (0.0,)
    units: ClassVar[dict[str, str]] = {
        "c_a": "N*s/m", "c_b": "N*s/(m*V)", "k": "N/m", "alpha_a": "N", "alpha_b": "N/V",
        "b": "s/m", "delta": "1", "smoothing_travel": "m",
    }  # fmt: skip

    def __post_init__(self) -> None:
        for f in ("c_a", "c_b", "k", "alpha_a", "alpha_b", "delta"):
            object.__setattr__(
                self, f, _check(f, getattr(self, f), nonneg=True, unit=self.units[f])
            )
        for f in ("b", "smoothing_travel"):
            object.__setattr__(
                self, f, _check(f, getattr(self, f), positive=True, unit=self.units[f])
            )
        self._check_common()

    def force(self, d, v, xi, L):
        u = xi[0]
        hyst = L.tanh(self.b * v + self.delta * _smooth_sign(d, self.smoothing_travel, L))
        return (
            (self.c_a + self.c_b * u) * v + self.k * d + (self.alpha_a + self.alpha_b * u) * hyst
        )  # [5]

    def mechanics(self, d, v, xi, c, L):
        return self.force(d, v, xi, L), (-self.eta * (xi[0] - c),)

    def rest_internal(self) -> tuple[float, ...]:
        return (self.rest_voltage(),)

    def small_motion(self) -> SmallMotion:
        """Jacobians of the force of [5]_ at rest: the tanh's slope is 1 at its argument 0.

        ``dF/dx = k + alpha delta / x_s``, ``dF/dx' = c + alpha b``, ``dF/du =
        c_b x' + alpha_b tanh(...) = 0`` at rest; ``u' = -eta (u - c)``.
        """
        u0 = self.rest_voltage()
        alpha = self.alpha_a + self.alpha_b * u0
        c = self.c_a + self.c_b * u0
        # columns: d, v, u, command
        force = np.array([self.k + alpha * self.delta / self.smoothing_travel, c + alpha * self.b,
                          0.0, 0.0])  # fmt: skip
        rates = np.array([[0.0, 0.0, -self.eta, self.eta]])
        return SmallMotion(force, rates, self._command_small_motion(1))

    def fastest_rate(self, car: QuarterCar, delay_on: DelayOn) -> float:
        if delay_on == "force":
            return self.eta
        umax = self.max_voltage
        slope = self.c_a + self.c_b * umax + (self.alpha_a + self.alpha_b * umax) * self.b
        return max(self.eta, slope / _relative_mass(car))
