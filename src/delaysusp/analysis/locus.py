"""Root locus in the delay: rightmost characteristic roots tracked over tau."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._util.progress import ProgressCallback, track
from ..model.dde import LinearDDE
from .quasipoly import QuasiPolynomial
from .roots import characteristic_roots

__all__ = ["RootLocus", "root_locus"]


@dataclass(frozen=True)
class RootLocus:
    """Rightmost roots at each delay of a grid.

    Attributes
    ----------
    taus : ndarray, shape (T,)
        Delays [s].
    roots : ndarray of complex, shape (T, count)
        Roots with ``Im s >= 0``; column ``j`` follows one branch (matched to
        the nearest root at the previous delay), not a fixed rank.
    spectral_abscissa : ndarray, shape (T,)
        Largest real part at each delay [1/s].
    max_residual : ndarray, shape (T,)
        Largest backward error at each delay [-].
    nodes : ndarray of int, shape (T,)
        Discretization size used at each delay.
    converged : ndarray of bool, shape (T,)
    """

    taus: np.ndarray
    roots: np.ndarray
    spectral_abscissa: np.ndarray
    max_residual: np.ndarray
    nodes: np.ndarray
    converged: np.ndarray

    def __repr__(self) -> str:
        t, a = self.taus, self.spectral_abscissa
        parts = [
            f"{t.size} delays {t.min():g}..{t.max():g} s",
            f"{self.roots.shape[1]} branches",
            f"spectral abscissa {np.nanmin(a):+.4g}..{np.nanmax(a):+.4g} 1/s",
        ]
        zeros = self.sign_changes()
        if zeros.size:
            shown = ", ".join(f"{z:.5g}" for z in zeros[:3]) + (", ..." if zeros.size > 3 else "")
            parts.append(f"crosses 0 near tau = {shown} s")
        else:
            parts.append("no sign change")
        if not np.all(self.converged):
            parts.append(f"not converged at {int(np.sum(~self.converged))} of {t.size} delays")
        return f"RootLocus({', '.join(parts)})"

    def plot(self, ax=None, **kwargs):
        """Spectral abscissa vs delay; returns the matplotlib Figure.

        :func:`delaysusp.plotting.roots.plot_spectral_abscissa` (imported here: the
        analysis layer loads matplotlib only when a figure is wanted); ``ax`` an
        Axes to draw on, ``kwargs`` its options (``analysis``: a
        :class:`~delaysusp.analysis.stability.StabilityAnalysis` whose crossing
        delays and stable windows are marked).
        """
        from ..plotting.roots import plot_spectral_abscissa

        return plot_spectral_abscissa(self, ax=ax, **kwargs)[0]

    def sign_changes(self) -> np.ndarray:
        """Delays [s] between grid points where the spectral abscissa changes sign
        (linear interpolation)."""
        a, t = self.spectral_abscissa, self.taus
        idx = np.flatnonzero(np.sign(a[:-1]) * np.sign(a[1:]) < 0)
        return t[idx] - a[idx] * (t[idx + 1] - t[idx]) / (a[idx + 1] - a[idx])

    def to_dict(self) -> dict:
        return {
            "tau": self.taus.tolist(),
            "spectral_abscissa": self.spectral_abscissa.tolist(),
            "roots": [
                [{"re": float(r.real), "im": float(r.imag)} for r in row] for row in self.roots
            ],
            "max_residual": self.max_residual.tolist(),
            "nodes": self.nodes.tolist(),
            "converged": self.converged.tolist(),
        }


def root_locus(
    system: LinearDDE | QuasiPolynomial,
    taus,
    count: int = 4,
    *,
    progress: ProgressCallback | None = None,
) -> RootLocus:
    """Track the ``count`` rightmost roots (``Im >= 0``) over the delays ``taus``.

    Parameters
    ----------
    system : LinearDDE or QuasiPolynomial
    taus : array_like
        Delays [s], >= 0, in the order to track.
    count : int
        Roots per delay.
    progress : callable, optional
        ``progress(done, total)`` after each delay.

    Returns
    -------
    RootLocus
    """
    taus = np.asarray(taus, dtype=float).reshape(-1)
    if taus.size == 0:
        raise ValueError("taus must not be empty")
    T = taus.size
    roots = np.full((T, count), np.nan + 0j)
    abscissa = np.empty(T)
    resid = np.empty(T)
    nodes = np.empty(T, dtype=int)
    conv = np.empty(T, dtype=bool)
    it = range(T)
    it = track(it, progress, total=T)
    prev = None
    for k in it:
        r = characteristic_roots(system, float(taus[k]), count)
        row = np.full(count, np.nan + 0j)
        row[: len(r.roots)] = r.roots
        if prev is not None:
            # match branches to the previous delay (Hungarian assignment on distance)
            cost = np.abs(prev[:, None] - row[None, :])
            cost = np.where(np.isfinite(cost), cost, 1e300)
            _, cols = linear_sum_assignment(cost)
            row = row[cols]
        roots[k] = row
        prev = row
        abscissa[k] = r.spectral_abscissa
        resid[k] = float(np.max(r.residuals, initial=0.0))
        nodes[k] = r.nodes
        conv[k] = r.converged
    return RootLocus(taus, roots, abscissa, resid, nodes, conv)
