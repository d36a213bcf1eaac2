"""The plain-numpy reference path of the RK4 delay scheme, written independently of the kernels.

One step at a time, delayed values by ``searchsorted`` and a cubic Hermite
interpolant of its own (:func:`_hermite_np`), force laws by
:meth:`_RefSystem.force` (a deliberate pair of
:func:`delaysusp.simulation._laws.law_force`): the scheme of
:mod:`delaysusp.simulation.integrate` (its Method section) transcribed
without the generated code, the batched kernel or the block path, so that
the tests can hold every one of those to it. ``integrate_dde(...,
method="reference")`` runs it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model.force_law import ForceLawKind


@dataclass
class _RefSystem:
    A: np.ndarray
    B: np.ndarray
    E: np.ndarray
    C: np.ndarray
    Cd: np.ndarray
    D: np.ndarray
    #: per force law: (code, params, b_force, d_force, delayed block or -1 for the current state)
    laws: list = field(default_factory=list)

    @staticmethod
    def force(law, pr, x, xd) -> float:
        # deliberate pair of _laws.law_force, written independently (the tests compare them)
        n = x.size
        if law == ForceLawKind.CLIPPED_LINEAR:
            return float(np.clip(pr[2 : 2 + n] @ xd + pr[2 + n :] @ x, pr[0], pr[1]))
        if law == ForceLawKind.SEMIACTIVE:
            demand = pr[2 : 2 + n] @ xd
            v = pr[2 + n :] @ xd
            if demand * v <= 0:
                return float(pr[0] * v)
            lo, hi = sorted((pr[0] * v, pr[1] * v))
            return float(np.clip(demand, lo, hi))
        if law in (ForceLawKind.PASSIVE, ForceLawKind.ONOFF):  # band at the current v
            v = float(pr[2 + n :] @ x)
            if law == ForceLawKind.PASSIVE:
                demand = float(pr[2 : 2 + n] @ xd)
            else:
                vd = float(pr[2 + n :] @ xd)
                demand = (pr[1] if float(pr[2 : 2 + n] @ xd) * vd > 0 else pr[0]) * vd
            if v == 0.0:
                return 0.0
            lo, hi = sorted((pr[0] * v, pr[1] * v))
            return float(min(max(demand, lo), hi))
        return 0.0

    def forces(self, x, xd):
        """``[(F_j, b_force_j, d_force_j)]``; law ``j`` reads its own block of the stacked ``xd``."""
        n = x.size
        out = []
        for law, pr, bf, df, blk in self.laws:
            own = x if blk < 0 else xd[blk * n : (blk + 1) * n]
            out.append((self.force(law, pr, x, own), bf, df))
        return out

    # xd: the stacked delayed state (B, Cd stacked to match)
    def f(self, x, xd, w):
        out = self.A @ x + self.B @ xd + self.E @ w
        for F, bf, _ in self.forces(x, xd):
            out = out + bf * F
        return out

    def y(self, x, xd, w):
        out = self.C @ x + self.Cd @ xd + self.D @ w
        for F, _, df in self.forces(x, xd):
            out = out + df * F
        return out


def _hermite_np(t0, t1, x0, f0, x1, f1, s):
    h = t1 - t0
    u = (s - t0) / h
    return (
        (2 * u**3 - 3 * u**2 + 1) * x0
        + (u**3 - 2 * u**2 + u) * h * f0
        + (-2 * u**3 + 3 * u**2) * x1
        + (u**3 - u**2) * h * f1
    )


def _integrate_reference(
    sys_, taus, t, ws, wm, we, phi, bound, X, Fs, Fe, Y, store, sumsq, peak
):  # fmt: skip
    N = t.size - 1
    X[0] = phi

    def delayed_one(s, last):
        if s <= 0:
            return phi.copy()
        j = int(np.searchsorted(t[: last + 2], s, side="left")) - 1
        j = min(max(j, 0), last)
        return _hermite_np(t[j], t[j + 1], X[j], Fs[j], X[j + 1], Fe[j], s)

    def delayed(s, last, fallback):
        """Stacked ``[x(s - tau_1); ...]``; ``fallback`` (the stage state) without delay."""
        if taus[0] == 0:  # one zero delay (several delays are all > 0)
            return fallback
        return np.concatenate([delayed_one(s - tau, last) for tau in taus])

    for i in range(N):
        t0, t1 = t[i], t[i + 1]
        h = t1 - t0
        x = X[i].copy()
        Fs[i] = sys_.f(x, delayed(t0, max(i - 1, 0), x), ws[i])
        k1 = Fs[i].copy()
        ys = sys_.y(x, delayed(t0, max(i - 1, 0), x), ws[i])
        iters = 1
        if 0 < np.min(taus) < h:
            iters = 4
            X[i + 1] = x + h * k1
            Fe[i] = k1
        for _ in range(iters):
            x2 = x + 0.5 * h * k1
            k2 = sys_.f(x2, delayed(t0 + 0.5 * h, i, x2), wm[i])
            x3 = x + 0.5 * h * k2
            k3 = sys_.f(x3, delayed(t0 + 0.5 * h, i, x3), wm[i])
            x4 = x + h * k3
            k4 = sys_.f(x4, delayed(t1, i, x4), we[i])
            xn = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            X[i + 1] = xn
            Fe[i] = sys_.f(xn, delayed(t1, i, xn), we[i])
        if not np.all(np.abs(X[i + 1]) <= bound):
            return i, True
        xm = _hermite_np(t0, t1, x, k1, X[i + 1], Fe[i], t0 + 0.5 * h)
        ym = sys_.y(xm, delayed(t0 + 0.5 * h, i, xm), wm[i])
        ye = sys_.y(X[i + 1], delayed(t1, i, X[i + 1]), we[i])
        sumsq += h / 6 * (ys**2 + 4 * ym**2 + ye**2)
        np.maximum(peak, np.max(np.abs([ys, ym, ye]), axis=0), out=peak)
        if store:
            Y[i] = ys
            Y[i + 1] = ye
    return N, False
