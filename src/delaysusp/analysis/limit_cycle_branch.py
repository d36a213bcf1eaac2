"""Continuation of the periodic orbits born at a Hopf point, in the delay.

From a Hopf point (:mod:`delaysusp.analysis.limit_cycle_hopf`), two small
orbits are computed with their amplitude fixed along the critical
eigenvector and ``tau`` free; pseudo-arclength continuation in
``(u, T, tau)`` with step control follows the branch through folds
(:func:`continue_branch`); where a step crosses a requested delay, the orbit
there is located by regula falsi on the arclength and solved with ``tau``
fixed. The branch's direction gives the Hopf bifurcation's criticality: the
orbit born at ``tau*`` exists on the side where the equilibrium is unstable
(supercritical) or where it is stable (subcritical).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from ..model.nonlinear import NonlinearDDE
from .limit_cycle_hopf import HopfPoint
from .limit_cycle_mesh import Mesh
from .limit_cycle_orbit import OrbitNotConverged, PeriodicOrbit, _Collocation, _newton

__all__ = ["Branch", "Criticality", "continue_branch"]

Criticality = Literal["supercritical", "subcritical"]


@dataclass
class Branch:
    """Periodic orbits continued from one Hopf point.

    Attributes
    ----------
    hopf : HopfPoint
    orbits : list of PeriodicOrbit
        Along the branch, in continuation order.
    criticality : {"supercritical", "subcritical"} or None
        From the side of ``tau*`` the branch leaves to (None if it never left ``tau*``).
    end : str
        Why the continuation stopped.
    at_targets : dict of int -> list of PeriodicOrbit
        Index of a requested delay -> the branch's orbits at exactly that delay
        (several where the branch folds back over it).
    """

    hopf: HopfPoint
    orbits: list[PeriodicOrbit]
    criticality: Criticality | None
    end: str
    at_targets: dict[int, list[PeriodicOrbit]] = field(default_factory=dict)

    @property
    def delays(self) -> np.ndarray:
        """``tau`` of each orbit [s]."""
        return np.array([o.tau for o in self.orbits])

    def to_dict(self) -> dict:
        """JSON-ready summary."""
        return {
            "hopf": self.hopf.to_dict(),
            "criticality": self.criticality,
            "end": self.end,
            "points": len(self.orbits),
            "tau_range": [float(self.delays.min()), float(self.delays.max())],
        }


def _weights(system: NonlinearDDE, hopf: HopfPoint) -> np.ndarray:
    """Per-state scale of the arclength metric: the Hopf eigenvector's moduli (floored)."""
    a = np.abs(hopf.eigenvector)
    return np.maximum(a, 1e-3 * a.max())


def _hopf_profile(mesh: Mesh, hopf: HopfPoint) -> np.ndarray:
    """``Re(v exp(2 pi i s))`` at the mesh's nodes, shape (n, N)."""
    s = mesh.node_positions
    return np.real(hopf.eigenvector[:, None] * np.exp(2j * np.pi * s)[None, :])


def continue_branch(
    system: NonlinearDDE,
    hopf: HopfPoint,
    tau_range: tuple[float, float],
    *,
    mesh: Mesh | None = None,
    first_amplitude: float = 1e-3,
    step: float = 0.02,
    max_step: float = 1.0,
    max_points: int = 400,
    targets: Sequence[float] = (),
    max_amplitude: float = 100.0,
    progress: Callable[[float], None] | None = None,
) -> Branch:
    """Follow the periodic orbits born at ``hopf`` by pseudo-arclength continuation.

    Parameters
    ----------
    system : NonlinearDDE
    hopf : HopfPoint
        Start (from :func:`~delaysusp.analysis.limit_cycle_hopf.hopf_points`).
    tau_range : (float, float)
        Stop when ``tau`` leaves it [s].
    mesh : Mesh, optional
        Collocation mesh (uniform 40 x degree 4 by default); kept along the branch.
    first_amplitude : float
        Amplitude of the first orbit along the eigenvector, in the metric's units
        (states scaled by the eigenvector's moduli, largest entry 1 SI unit).
    step, max_step : float
        First and largest arclength step in the metric ``|dU / w|_rms, dtau / tau*``.
    max_points : int
        Bound on the orbits computed.
    targets : sequence of float
        Delays [s] at which the orbits are wanted: where a step crosses one, the
        crossing is located by regula falsi on the arclength (each trial an
        arclength-constrained solve) and the orbit solved there with ``tau`` fixed.
    max_amplitude : float
        Stop when the orbit's RMS amplitude in the metric's units passes it (a
        linear damper's centre at ``tau*`` grows without bound at fixed ``tau``).
    progress : callable, optional
        Called with the current ``tau`` after each orbit.

    Returns
    -------
    Branch
    """
    mesh = mesh or Mesh.uniform()
    col = _Collocation(system, mesh)
    n, N = system.n, mesh.nodes
    x0 = system.equilibrium[:, None] * np.ones((1, N))
    V = _hopf_profile(mesh, hopf)
    wts = _weights(system, hopf)
    tau_scale = max(hopf.tau, 1e-3)
    vn = float(np.sum((V / wts[:, None]) ** 2) / N)

    def amp_eq(eps):  # <U - x0, V>_w / N = eps * vn fixes the amplitude along v
        def f(U, T, tau):
            g = (V / wts[:, None] ** 2) / N
            return float(np.sum(g * (U - x0)) - eps * vn), np.concatenate([g.ravel(), [0, 0]])

        return f

    T0 = 2 * np.pi / hopf.omega
    orbits = []
    for eps in (first_amplitude, 2 * first_amplitude):
        U = x0 + eps * V
        U, T, tau, it, res = _newton(col, U, T0, hopf.tau, U.copy(), amp_eq(eps), free_tau=True)
        orbits.append(PeriodicOrbit(tau, T, mesh, U, res, it))

    root_n = math.sqrt(N)

    def vec(U, tau):  # the arclength metric's coordinates: scaled states, tau / tau*
        return np.concatenate([((U - x0) / wts[:, None]).ravel() / root_n, [tau / tau_scale]])

    scale_vec = np.concatenate([(np.ones((n, N)) / wts[:, None]).ravel() / root_n, [1 / tau_scale]])
    end = f"reached {max_points} points"
    at_targets: dict[int, list[PeriodicOrbit]] = {}
    ds = step
    amp_max = 0.0
    lo, hi = tau_range
    while len(orbits) < max_points:
        a, b = orbits[-2], orbits[-1]
        za, zb = vec(a.profile, a.tau), vec(b.profile, b.tau)
        chord = float(np.linalg.norm(zb - za))
        t = (zb - za) / chord
        dT = (b.period - a.period) / chord
        grad = t * scale_vec
        grad = np.concatenate([grad[:-1], [0.0, grad[-1]]])  # d/d(U, T, tau)

        def along(
            sigma, zb=zb, t=t, b=b, dT=dT, grad=grad
        ):  # the branch point at arclength sigma from b
            zp = zb + sigma * t
            Up = x0 + (zp[:-1].reshape(n, N) * root_n) * wts[:, None]

            def arc(Uc, Tc, tc, zp=zp, t=t, grad=grad):
                return float(np.dot(vec(Uc, tc) - zp, t)), grad

            return _newton(
                col, Up, b.period + sigma * dT, zp[-1] * tau_scale, b.profile, arc, free_tau=True
            )

        try:
            U, T, tau, it, res = along(ds)
        except OrbitNotConverged:
            ds /= 2
            if ds < 1e-6:
                end = "the step size fell below 1e-6"
                break
            continue
        for k, target in enumerate(targets):
            if (b.tau - target) * (tau - target) <= 0 and b.tau != target:
                hit = _locate(along, ds, b.tau, tau, target, col, U, T)
                if hit is not None:
                    at_targets.setdefault(k, []).append(hit)
        o = PeriodicOrbit(tau, T, mesh, U, res, it)
        orbits.append(o)
        if progress is not None:
            progress(tau)
        amp = float(np.sqrt(np.mean(((U - U.mean(axis=1, keepdims=True)) / wts[:, None]) ** 2)))
        amp_max = max(amp_max, amp)
        if it <= 3:
            ds = min(ds * 1.5, max_step)
        elif it >= 7:
            ds /= 1.5
        if not lo <= tau <= hi:
            end = f"tau left [{lo:g}, {hi:g}] s"
            break
        if amp > max_amplitude:
            end = f"the amplitude passed {max_amplitude:g} (scaled): no bounded orbit"
            break
        turned = float(np.sum((U - x0) * (b.profile - x0))) < 0  # through zero amplitude
        if amp_max > 20 * first_amplitude and (amp < 0.02 * amp_max or turned):
            end = (
                f"the orbit shrank back to the equilibrium at tau = {tau:g} s (another Hopf point)"
            )
            break
    return Branch(hopf, orbits, _criticality(hopf, orbits), end, at_targets)


def _locate(along, ds, tau_a, tau_b, target, col, U_b, T_b) -> PeriodicOrbit | None:
    """The orbit at delay ``target`` between arclength 0 (``tau_a``) and ``ds`` (``tau_b``).

    Illinois regula falsi on the arclength, then Newton with ``tau`` fixed.
    """
    s0, f0 = 0.0, tau_a - target
    s1, f1 = ds, tau_b - target
    U, T = U_b, T_b
    span = abs(tau_b - tau_a) or 1.0
    for _ in range(8):
        # near enough for the fixed-tau Newton: 1e-2 of the step's delay span
        if abs(f1) <= 1e-2 * span or abs(s1 - s0) < 1e-12 * ds:
            break
        sm = s1 - f1 * (s1 - s0) / (f1 - f0)
        try:
            U, T, tau, _, _ = along(sm)
        except OrbitNotConverged:
            return None
        fm = tau - target
        if fm * f1 < 0:
            s0, f0 = s1, f1
        else:
            f0 /= 2  # Illinois: the retained end's value halved
        s1, f1 = sm, fm
    try:
        U, T, _, it, res = _newton(col, U, T, target, U.copy())
    except OrbitNotConverged:
        return None
    return PeriodicOrbit(target, T, col.mesh, U, res, it)


def _criticality(hopf: HopfPoint, orbits: Sequence[PeriodicOrbit]) -> Criticality | None:
    """Super- if the branch leaves ``tau*`` to the side where the equilibrium is unstable."""
    for o in orbits:
        d = o.tau - hopf.tau
        if abs(d) > 1e-6 * max(hopf.tau, 1e-6):
            # unstable side: tau > tau* for a destabilising crossing, tau < tau* otherwise
            return "supercritical" if d * hopf.direction > 0 else "subcritical"
    return None
