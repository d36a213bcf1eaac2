"""Root locus in the delay: rightmost characteristic roots tracked over tau.

From the second delay on, the roots are continued by Newton's method on the
exact quasi-polynomial from the previous delay's, and kept when the argument
principle counts no other root right of them
(:func:`~delaysusp.analysis.roots.newton_continued_roots`): exact roots, none
missed, no eigensolve. Where that fails (a root joins the rightmost set,
Newton changes branch, a system of delayed rank > 1) the delay takes one
eigensolve that the continued roots verify
(:func:`~delaysusp.analysis.roots.continued_roots`), and where that check
fails too, :func:`~delaysusp.analysis.roots.characteristic_roots` from
scratch, whose convergence check costs 4.4 eigensolves' worth. The same roots
as from scratch at every delay, to round-off (tests/test_roots_continuation.py).
"""

from __future__ import annotations

import itertools
import warnings
from dataclasses import dataclass

import numpy as np

from .._util.progress import ProgressCallback
from ..model.dde import LinearDDE
from .quasipoly import QuasiPolynomial
from .roots import (
    MAX_NODES,
    CharacteristicRoots,
    characteristic_roots,
    continued_roots,
    dde_from_quasi_polynomial,
    max_resolved_delay,
    newton_continued_roots,
    required_nodes,
    resolvable,
)

__all__ = ["RootLocus", "root_locus", "locus_work", "MAX_LOCUS_WORK"]

#: Most work a locus may take, in discretisations of the largest size (``MAX_NODES``
#: Chebyshev nodes: one eigenvalue problem of order ``n (MAX_NODES + 1)``, about 2 s on
#: one core for the quarter car), so about a minute; :func:`locus_work` estimates it
#: before anything runs.
MAX_LOCUS_WORK = 25.0
#: Fixed cost of one delay (small discretisations, Newton, residuals, assignment),
#: in the same unit (measured: 30-70 ms a delay below 0.1 s).
_POINT_WORK = 0.02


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
    exact_unstable_roots : ndarray of int or None, shape (T,)
        Roots with ``Re s > 0`` at each delay from the exact crossing analysis,
        when given to :func:`root_locus`.
    resolved : ndarray of bool, shape (T,)
        Converged and, where the exact count is known, consistent with it
        (:meth:`~delaysusp.analysis.roots.CharacteristicRoots.consistent_with`).
    """

    taus: np.ndarray
    roots: np.ndarray
    spectral_abscissa: np.ndarray
    max_residual: np.ndarray
    nodes: np.ndarray
    converged: np.ndarray
    exact_unstable_roots: np.ndarray | None = None
    resolved: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.resolved is None:
            object.__setattr__(self, "resolved", np.asarray(self.converged, dtype=bool).copy())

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
        if not np.all(self.resolved):
            parts.append(f"not resolved at {int(np.sum(~self.resolved))} of {t.size} delays")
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
            "resolved": self.resolved.tolist(),
            "exact_unstable_roots": (
                None if self.exact_unstable_roots is None else self.exact_unstable_roots.tolist()
            ),
        }


def locus_work(system: LinearDDE | QuasiPolynomial, taus) -> float:
    """Estimated work of :func:`root_locus` over ``taus``, in discretisations of ``MAX_NODES``.

    Each delay starts from :func:`~delaysusp.analysis.roots.required_nodes` and
    is checked against a finer discretization (half as many nodes again); an
    eigenvalue problem costs the cube of its order. Computed before any matrix
    is built.
    """
    taus = np.asarray(taus, dtype=float).reshape(-1)
    if taus.size == 0:
        return 0.0
    # the node count grows linearly in tau: two evaluations give it on the whole axis
    lo, hi = float(taus.min()), float(taus.max())
    n_lo, n_hi = required_nodes(system, lo), required_nodes(system, hi)
    slope = (n_hi - n_lo) / (hi - lo) if hi > lo else 0.0
    nodes = np.minimum(1.5 * (n_lo + slope * (taus - lo)), MAX_NODES)
    return float(np.sum((nodes / MAX_NODES) ** 3) + _POINT_WORK * taus.size)


def root_locus(
    system: LinearDDE | QuasiPolynomial,
    taus,
    count: int = 4,
    *,
    exact_unstable_roots=None,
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
    exact_unstable_roots : array_like of int, optional
        Roots with ``Re s > 0`` at each delay from the exact crossing analysis
        (:meth:`~delaysusp.analysis.stability.StabilityAnalysis.unstable_roots_at`):
        each delay whose spectral roots contradict it is flagged as not resolved.
    progress : callable, optional
        ``progress(done, total)`` after each delay.

    Returns
    -------
    RootLocus

    Raises
    ------
    ValueError
        Before any computation, when a delay is beyond the spectral method's
        reach (:func:`~delaysusp.analysis.roots.max_resolved_delay`) or the
        locus would take more than :data:`MAX_LOCUS_WORK` (:func:`locus_work`);
        the message states the limit.
    """
    taus = np.asarray(taus, dtype=float).reshape(-1)
    if taus.size == 0:
        raise ValueError("taus must not be empty")
    if not np.all(np.isfinite(taus)) or np.any(taus < 0):
        raise ValueError("taus must be finite and >= 0 [s]")
    T = taus.size
    far = float(taus.max())
    if not resolvable(system, far):
        raise ValueError(
            f"the roots at tau = {far:g} s need about {required_nodes(system, far):.4g} "
            f"Chebyshev nodes and a finer check, more than the limit of {MAX_NODES}: delays up to "
            f"{max_resolved_delay(system):.4g} s can be resolved"
        )
    work = locus_work(system, taus)
    if work > MAX_LOCUS_WORK:
        most = int(T * MAX_LOCUS_WORK / work)
        raise ValueError(
            f"a locus over {T} delays up to {far:g} s takes about {work:.3g} units of work "
            f"(one unit: a discretisation with {MAX_NODES} nodes), more than the limit "
            f"{MAX_LOCUS_WORK:g}: use at most about {max(most, 1)} delays"
        )
    exact = None
    if exact_unstable_roots is not None:
        exact = np.asarray(exact_unstable_roots, dtype=np.int64).reshape(-1)
        if exact.size != T:
            raise ValueError(f"exact_unstable_roots has {exact.size} entries for {T} delays")
    dde = system if isinstance(system, LinearDDE) else dde_from_quasi_polynomial(system)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # flagged in `converged`
        found = _continued_locus(dde, taus, count, progress)
    roots = np.full((T, count), np.nan + 0j)
    abscissa = np.empty(T)
    resid = np.empty(T)
    nodes = np.empty(T, dtype=int)
    conv = np.empty(T, dtype=bool)
    resolved = np.empty(T, dtype=bool)
    prev = None
    for k, r in enumerate(found):
        row = np.full(count, np.nan + 0j)
        row[: len(r.roots)] = r.roots
        if prev is not None:
            # match branches to the previous delay (Hungarian assignment on distance)
            cost = np.abs(prev[:, None] - row[None, :])
            cost = np.where(np.isfinite(cost), cost, 1e300)
            row = row[_assignment(cost)]
        roots[k] = row
        prev = row
        abscissa[k] = r.spectral_abscissa
        resid[k] = float(np.max(r.residuals, initial=0.0))
        nodes[k] = r.nodes
        conv[k] = r.converged
        resolved[k] = r.converged if exact is None else r.consistent_with(int(exact[k]))
    return RootLocus(taus, roots, abscissa, resid, nodes, conv, exact, resolved)


def _assignment(cost: np.ndarray) -> np.ndarray:
    """Column of each row in the assignment of least total ``cost`` (square matrix).

    Up to 6 branches by trying every permutation (720 at most, one numpy sum):
    ``scipy.optimize`` takes 0.4-1 s to import for this alone; beyond, its
    Hungarian ``linear_sum_assignment`` (same optimum).
    """
    n = cost.shape[0]
    if n > 6:
        from scipy.optimize import linear_sum_assignment

        return linear_sum_assignment(cost)[1]
    perms = np.array(list(itertools.permutations(range(n))), dtype=int).reshape(-1, n)
    total = cost[np.arange(n), perms].sum(axis=1)
    return perms[int(np.argmin(total))]


def _checked_roots(
    dde: LinearDDE, tau: float, previous, count: int, nodes: int
) -> CharacteristicRoots:
    """Roots at ``tau`` confirmed by an eigensolve: continued from ``previous`` (with the usual
    Chebyshev nodes, then with ``nodes``, the size that resolved the last checked delay)
    where that passes its check, else from scratch."""
    r = None
    if previous is not None and previous.converged:
        r = continued_roots(dde, tau, previous.roots, count)
        if r is None and nodes > 0:  # the size that resolved the last checked delay
            r = continued_roots(dde, tau, previous.roots, count, min_nodes=nodes)
    if r is None or not r.converged:
        r = characteristic_roots(dde, tau, count)
    return r


def _continued_locus(
    dde: LinearDDE, taus: np.ndarray, count: int, progress: ProgressCallback | None
) -> list[CharacteristicRoots]:
    """The roots at each delay: Newton continuation checked by the argument principle.

    From the second delay on, the roots come from Newton's method alone, started
    from the previous delay's, and are kept when the argument principle finds no
    other root right of them
    (:func:`~delaysusp.analysis.roots.newton_continued_roots`: exact roots, none
    missed). Where that fails (a root joined the set, Newton changed branch, a
    root on the line counted) or the system is not of rank one, the delay is
    computed with an eigensolve (:func:`_checked_roots`).
    """
    T = taus.size
    qp = None
    if dde.is_single_delay and dde.delayed_rank() == 1:
        from .quasipoly import quasi_polynomial_from_dde

        qp = quasi_polynomial_from_dde(dde)
    out: list[CharacteristicRoots] = []
    nodes = 0  # the discretization that resolved the last delay that needed one
    if progress is not None:
        progress(0, T)
    for k in range(T):
        tau = float(taus[k])
        prev = out[-1] if out else None
        r = None
        if prev is not None and prev.converged and qp is not None:
            r = newton_continued_roots(dde, tau, prev.roots, count, qp=qp)
        if r is None:
            r = _checked_roots(dde, tau, prev, count, nodes)
            nodes = r.nodes
        out.append(r)
        if progress is not None:
            progress(k + 1, T)
    return out
