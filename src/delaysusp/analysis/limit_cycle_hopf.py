"""Where the periodic orbits are born: the Hopf points of the linearisation, and its growth rate.

:func:`hopf_points` gives the delays where a root pair of the system's
linearisation crosses the imaginary axis (exact crossing analysis,
:func:`~delaysusp.analysis.dde_stability.analyze_dde_stability`), with the
critical eigenvector the continuation starts along.
:func:`linear_growth_rate` is what the linear model predicts instead of an
orbit: the spectral abscissa at each delay. A damper whose rest is a
continuum of equilibria (Bouc--Wen's hysteresis memory: ``s = 0`` a root at
every delay, its eigenvector a null vector of ``A`` and ``B``) is analysed
with that root deflated (:func:`_deflated`, :func:`neutral_zero_root`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.nonlinear import NonlinearDDE

__all__ = ["HopfPoint", "hopf_points", "neutral_zero_root", "linear_growth_rate", "MAX_DELAY"]

#: Largest delay [s] accepted: 100 times the paper's critical delay (tau* ~ 0.0104 s, Wang
#: et al. 2023, Table 2) and past every ride-frequency period (1 s); the collocation
#: mesh must resolve the delay, and the root finder's discretisation grows with it.
MAX_DELAY = 1.0


@dataclass(frozen=True)
class HopfPoint:
    """A pair of roots of the linearisation crossing the imaginary axis.

    Attributes
    ----------
    tau : float
        Crossing delay [s].
    omega : float
        Crossing frequency [rad/s].
    direction : int
        +1: the pair moves right as ``tau`` grows (destabilising), -1: left.
    unstable_after : int
        Roots in the right half-plane just past ``tau``.
    eigenvector : ndarray of complex, shape (n,)
        Null vector of ``i omega I - A - B exp(-i omega tau)``, largest entry 1.
    """

    tau: float
    omega: float
    direction: int
    unstable_after: int
    eigenvector: np.ndarray

    def to_dict(self) -> dict:
        """JSON-ready."""
        return {
            "tau": self.tau,
            "frequency_hz": self.omega / (2 * math.pi),
            "direction": self.direction,
            "unstable_roots_after": self.unstable_after,
        }


def hopf_points(system: NonlinearDDE, tau_max: float):
    """Hopf points of ``system``'s linearisation on ``[0, tau_max]``, and the stability record.

    Returns
    -------
    (list of HopfPoint, StabilityAnalysis)
    """
    from .dde_stability import analyze_dde_stability

    lin = system.linearization
    if lin is None:
        raise ValueError("the system has no linearization: no exact Hopf point to start from")
    stab = analyze_dde_stability(_deflated(lin) or lin, tau_max)
    out = []
    for sw in stab.switches:
        Mx = 1j * sw.omega * np.eye(lin.order) - lin.A - lin.B * np.exp(-1j * sw.omega * sw.tau)
        _, _, vh = np.linalg.svd(Mx)
        v = vh[-1].conj()
        v = v / v[np.argmax(np.abs(v))]
        out.append(HopfPoint(sw.tau, sw.omega, sw.direction, sw.unstable_roots_after, v))
    return out, stab


def _deflated(lin):
    """``lin`` without its delay-independent zero root, when the root's eigenvector ``v0``
    is a null vector of ``A`` and of ``B`` (a direction of rest states no state feels).

    In an orthonormal basis ``[V1, v0]`` the last column of ``A`` and of ``B`` is then 0:
    ``det(sI - A - B e^(-s tau)) = s det(sI - A1 - B1 e^(-s tau))`` with ``A1 = V1^T A V1``,
    ``B1 = V1^T B V1``, the other roots exactly. ``None`` if there is no such root (the
    exact crossing analysis is then run on ``lin`` itself; a singular ``A + B`` there
    can hide crossings of the Kronecker-sum eigenproblem).
    """
    from ..model.dde import LinearDDE

    if not neutral_zero_root(lin):
        return None
    A, B = lin.A, lin.B
    _, _, vh = np.linalg.svd(A + B)
    v0 = vh[-1]
    scale = np.linalg.norm(A, 2) + np.linalg.norm(B, 2)
    if np.linalg.norm(A @ v0) > 1e-12 * scale or np.linalg.norm(B @ v0) > 1e-12 * scale:
        return None
    U, _, _ = np.linalg.svd(v0[:, None])
    V1 = U[:, 1:]
    return LinearDDE(A=V1.T @ A @ V1, B=V1.T @ B @ V1, description="deflated: s = 0 removed")


def neutral_zero_root(lin) -> bool:
    """Whether ``s = 0`` is a simple, delay-independent root of ``lin`` and ``A + B`` has
    no other eigenvalue on the imaginary axis (a one-parameter family of equilibria).

    The test of :func:`~delaysusp.analysis.dde_stability.analyze_dde_stability`:
    ``|det(A + B)| <= 1e-13 prod_i ||(A + B)_i||``, and exactly one eigenvalue of
    ``A + B`` on the axis to round-off.
    """
    from .dde_stability import zero_delay_roots_count

    if lin is None:
        return False
    M = lin.A + lin.B
    if abs(np.linalg.det(M)) > 1e-13 * np.prod(np.linalg.norm(M, axis=1)):
        return False
    return zero_delay_roots_count(lin.A, lin.B)[1] == 1


def linear_growth_rate(system: NonlinearDDE, delays) -> np.ndarray:
    """Spectral abscissa of the system's linearisation at each delay [1/s].

    What the linear model predicts instead of a limit cycle: the oscillation
    grows like ``exp(sigma t)`` without bound where ``sigma > 0``. ``sigma`` is
    the largest real part of a root of ``det(lambda I - A - B exp(-lambda tau)) = 0``
    (all root pairs, not only the one born at ``tau*``: past a later Hopf point
    another pair can be the rightmost), from
    :func:`~delaysusp.analysis.roots.characteristic_roots`. A delay-independent
    zero root (a continuum of rest states, :func:`neutral_zero_root`) is left
    out: the deflated system's roots are used where it is exact.

    Parameters
    ----------
    system : NonlinearDDE
        With a ``linearization``.
    delays : sequence of float
        Delays [s], finite, in ``[0, MAX_DELAY]``.
    """
    from .roots import characteristic_roots

    lin = system.linearization
    if lin is None:
        raise ValueError("the system has no linearization: no linear growth rate")
    delays = np.asarray(delays, float)
    if not np.all(np.isfinite(delays)) or np.any(delays < 0) or np.any(delays > MAX_DELAY):
        raise ValueError(f"delays must be finite, in [0, {MAX_DELAY:g}] s")
    dde = _deflated(lin) or lin
    drop_zero = dde is lin and neutral_zero_root(lin)
    out = np.empty(len(delays))
    for k, tau in enumerate(delays):
        roots = characteristic_roots(dde, float(tau), count=3).roots
        if drop_zero:  # s = 0 at every delay, not deflatable: not a growth rate
            roots = roots[np.abs(roots) > 1e-9 * (1.0 + np.abs(roots).max(initial=0.0))]
        out[k] = float(roots.real.max()) if len(roots) else -math.inf
    return out
