"""Rightmost characteristic roots of ``x' = A x + sum_k B_k x(t - tau_k)``.

Two stages, as TRACE-DDE and DDE-BIFTOOL do it [1]_ [2]_:

1. **Pseudospectral collocation** of the infinitesimal generator of the
   solution semigroup on ``C([-tau, 0], R^n)``: the state is represented by
   its values at the ``N + 1`` Chebyshev extremal nodes
   ``theta_j = tau (cos(j pi / N) - 1) / 2`` (``theta_0 = 0``). The rows
   ``j >= 1`` are the Chebyshev differentiation matrix (``d/dtheta``); the
   row ``j = 0`` is the splicing condition ``x'(0) = A x(0) + B x(-tau)``.
   The eigenvalues of this ``n (N + 1)`` square matrix converge
   spectrally to the rightmost characteristic roots [1]_. With several
   delays the nodes span ``[-tau_max, 0]`` and each ``x(-tau_k)`` is the
   interpolant of the node values (:mod:`~delaysusp.analysis.collocation`).
2. **Newton refinement** of each wanted eigenvalue on the characteristic
   equation ``det M(s) = 0``, ``M(s) = s I - A - B exp(-s tau)`` (eq. 3-4 of
   the paper for the quarter car), with Jacobi's formula
   ``(det M)' / det M = tr(M^{-1} M')`` so that the step is
   ``s <- s - 1 / tr(M(s)^{-1} M'(s))``, ``M' = I + tau B exp(-s tau)``
   (with several delays ``M(s) = s I - A - sum_k B_k exp(-s tau_k)``).

Every function takes the delay as a number (for a system with several named
delays: all equal) or, for several delays, as a sequence in the order of
``dde.delay_names`` or a mapping name -> value [s]; the discretization is
sized by the largest delay.

The discretization size ``N`` is chosen from the scale of the wanted roots
(:func:`required_nodes`, known before any matrix is built, so a delay beyond
the method's reach is refused at no cost: :func:`max_resolved_delay`) and then *checked*: ``N`` grows until the wanted eigenvalues agree with those
of a finer discretization (roots with large ``|Im s| tau`` need more nodes).
The residual reported for every root is the normwise backward error of the
nonlinear eigenproblem [3]_,
``sigma_min(M(s)) / (|s| + ||A||_2 + ||B||_2 |exp(-s tau)|)``.

References
----------
.. [1] Breda D., Maset S., Vermiglio R. "Pseudospectral differencing methods
   for characteristic roots of delay differential equations". SIAM J. Sci.
   Comput. 27(2): 482-495, 2005. DOI 10.1137/030601600
.. [2] Engelborghs K., Luzyanina T., Roose D. "Numerical bifurcation analysis
   of delay differential equations using DDE-BIFTOOL". ACM TOMS 28(1): 1-21,
   2002. DOI 10.1145/513001.513002
.. [3] Tisseur F. "Backward error and condition of polynomial eigenvalue
   problems". Linear Algebra Appl. 309: 339-361, 2000.
   DOI 10.1016/S0024-3795(99)00063-4
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..model.dde import LinearDDE
from .collocation import (
    backward_error,
    newton_refine,
)
from .quasipoly import QuasiPolynomial
from .quasipoly_roots import _newton_quasi_polynomial, _shifted, rhp_winding_count
from .reduced_collocation import reduced_collocation_matrix
from .root_scale import (
    MAX_NODES,
    dde_from_quasi_polynomial,
    effective_delays,
    initial_nodes,
    max_resolved_delay,
    required_nodes,
    resolvable,
    rhp_radius,
    root_scale,
)

__all__ = [
    "CharacteristicRoots",
    "characteristic_roots",
    "rhp_radius",
    "count_unstable_roots",
    "spectral_unstable_count",
    "rhp_winding_count",
    "required_nodes",
    "max_resolved_delay",
    "resolvable",
    "dde_from_quasi_polynomial",
    "MAX_NODES",
]

_EIG_RTOL = 1e-5  # agreement of wanted eigenvalues between two discretizations
_AXIS_RTOL = 1e-8  # |Re s| below this (relative to |s| + 1) is on the imaginary axis to round-off


# ---------------------------------------------------------------------------
# result
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class CharacteristicRoots:
    """Rightmost characteristic roots at one delay.

    Attributes
    ----------
    tau : float
        Delay [s]; with several delays the largest one.
    roots : ndarray of complex
        Roots with ``Im s >= 0`` (each conjugate pair once), sorted by real
        part descending [1/s].
    residuals : ndarray of float
        Backward error of each root [-] (:func:`backward_error`).
    nodes : int
        Discretization size ``N`` used (0 at tau = 0, where the roots are
        the eigenvalues of ``A + B``).
    converged : bool
        The wanted eigenvalues agreed between ``N`` and a finer discretization
        and every Newton iteration converged.
    newton_converged : ndarray of bool
        Per root.
    notes : list of str
    delays : dict of str to float or None
        With several delays: each by name [s] (``None`` for one delay).
    """

    tau: float
    roots: np.ndarray
    residuals: np.ndarray
    nodes: int
    converged: bool
    newton_converged: np.ndarray
    notes: list[str] = field(default_factory=list)
    delays: dict[str, float] | None = None

    def _where(self) -> str:
        if self.delays is None:
            return f"tau={self.tau:g} s"
        return ", ".join(f"{k}={v:g}" for k, v in self.delays.items()) + " s"

    def __len__(self) -> int:
        return len(self.roots)

    def __repr__(self) -> str:
        if not len(self.roots):
            return f"CharacteristicRoots({self._where()}, no roots)"
        top = self.roots[0]
        if top.real > 0:
            more = "+" if self.roots[-1].real > 0 else ""  # every root given is unstable
            verdict = f"unstable, {self.unstable_count}{more} roots with Re s > 0"
        elif top.real < 0:
            verdict = "stable"
        else:
            verdict = "marginal"
        if not self.converged:
            verdict += ", not converged"
        return (
            f"CharacteristicRoots({self._where()}, {len(self.roots)} roots, "
            f"rightmost {_format_root(top)} 1/s, {verdict})"
        )

    def plot(self, ax=None):
        """Roots (and conjugates) in the complex plane; returns the matplotlib Figure.

        :func:`delaysusp.plotting.roots.plot_roots` (imported here: the analysis
        layer loads matplotlib only when a figure is wanted); ``ax`` an Axes to draw on.
        """
        from ..plotting.roots import plot_roots

        return plot_roots(self, ax)[0]

    @property
    def spectral_abscissa(self) -> float:
        """Largest real part of a characteristic root [1/s]."""
        return float(self.roots[0].real) if len(self.roots) else -math.inf

    @property
    def damping_ratio(self) -> np.ndarray:
        """``-Re s / |s|`` of each root [-] (1 for a real negative root)."""
        mod = np.abs(self.roots)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(mod > 0, -self.roots.real / mod, np.nan)

    @property
    def frequency_hz(self) -> np.ndarray:
        """Damped frequency ``Im s / (2 pi)`` of each root [Hz]."""
        return self.roots.imag / (2.0 * math.pi)

    @property
    def natural_frequency_hz(self) -> np.ndarray:
        """``|s| / (2 pi)`` of each root [Hz]."""
        return np.abs(self.roots) / (2.0 * math.pi)

    @property
    def multiplicity(self) -> np.ndarray:
        """Roots per entry: 2 for a complex pair, 1 for a real root."""
        return np.where(self.roots.imag > 0, 2, 1)

    @property
    def unstable_count(self) -> int:
        """Roots (with conjugates) among :attr:`roots` with ``Re s > 0``."""
        return int(self.multiplicity[self.roots.real > 0].sum())

    def consistent_with(self, unstable: int) -> bool:
        """The roots agree with an exact count of roots with ``Re s > 0`` (conjugates included).

        The crossing analysis knows that count at every delay
        (:meth:`~delaysusp.analysis.stability.StabilityAnalysis.unstable_roots_at`);
        a spectral result that contradicts it is not resolved. A root within
        round-off of the imaginary axis (``|Re s| <= 1e-8 (|s| + 1)``) may count
        either way; when every root given is in the right half plane, the exact
        count may be larger (more unstable roots than were asked for). An
        unconverged result is never consistent.
        """
        if not self.converged:
            return False
        tol = _AXIS_RTOL * (np.abs(self.roots) + 1.0)
        mult = self.multiplicity
        strict = int(mult[self.roots.real > tol].sum())
        loose = int(mult[self.roots.real >= -tol].sum())
        if strict <= unstable <= loose:
            return True
        every_root_unstable = len(self.roots) > 0 and bool(np.all(self.roots.real >= -tol))
        return every_root_unstable and unstable >= strict

    def to_dict(self) -> dict:
        """JSON-ready dict: ``roots`` as ``{"re", "im"}``, ``spectral_abscissa`` and details."""
        where = {"tau": self.tau} if self.delays is None else {"delays": dict(self.delays)}
        return {
            **where,
            "roots": [{"re": float(r.real), "im": float(r.imag)} for r in self.roots],
            "spectral_abscissa": self.spectral_abscissa,
            "residuals": self.residuals.tolist(),
            "damping_ratio": self.damping_ratio.tolist(),
            "frequency_hz": self.frequency_hz.tolist(),
            "natural_frequency_hz": self.natural_frequency_hz.tolist(),
            "nodes": self.nodes,
            "converged": self.converged,
            "notes": list(self.notes),
        }


# ---------------------------------------------------------------------------
# driver
# ---------------------------------------------------------------------------


def _format_root(s: complex) -> str:
    """``"+0.1884±94.997i"`` (a pair once, ``Im >= 0``) or ``"-3.2"`` (real) [1/s]."""
    s = complex(s)
    if s.imag == 0.0:
        return f"{s.real:+.5g}"
    return f"{s.real:+.5g}±{abs(s.imag):.5g}i"


def _upper(ev: np.ndarray) -> np.ndarray:
    """Eigenvalues with ``Im >= 0``, sorted by real part descending."""
    ev = ev[ev.imag >= 0]
    return ev[np.argsort(-ev.real, kind="stable")]


def _select(ev: np.ndarray, count: int | None, re_min: float | None) -> np.ndarray:
    up = _upper(ev)
    keep = np.ones(up.shape, dtype=bool)
    if re_min is not None:
        keep &= up.real >= re_min
    if count is not None:
        rank = np.zeros(up.shape, dtype=bool)
        rank[:count] = True
        keep = (keep | rank) if re_min is not None else rank
    return up[keep]


def _matched(wanted: np.ndarray, other: np.ndarray, scale: float) -> bool:
    if wanted.size == 0:
        return True
    if other.size == 0:
        return False
    d = np.abs(wanted[:, None] - other[None, :]).min(axis=1)
    return bool(np.all(d <= _EIG_RTOL * (np.abs(wanted) + scale)))


def _eigvals(dde: LinearDDE, tau, nodes: int) -> np.ndarray:
    # numpy's eigvals is LAPACK's balanced dgeev, as scipy.linalg.eigvals; scipy.linalg
    # only added 0.3 s of imports to every `roots` run. The matrix is reduced to the
    # delayed matrices' row space (reduced_collocation.py): the same eigenvalues less
    # spurious copies, n + r N instead of n (N + 1) (the full car: 25 times less work).
    return np.linalg.eigvals(reduced_collocation_matrix(dde, tau, nodes))


def characteristic_roots(
    system: LinearDDE | QuasiPolynomial,
    tau,
    count: int | None = 6,
    *,
    re_min: float | None = None,
    nodes: int | None = None,
    max_nodes: int = MAX_NODES,
) -> CharacteristicRoots:
    """Rightmost characteristic roots of ``x' = A x + sum_k B_k x(t - tau_k)`` at given delays.

    Parameters
    ----------
    system : LinearDDE or QuasiPolynomial
        The DDE, or a retarded quasi-polynomial ``P(s) + Q(s) exp(-s tau)``
        (eq. 15), turned into its companion-form DDE.
    tau : float or sequence of float or dict
        Delay [s], >= 0. For a system with several delays: a number (all
        equal), a sequence in the order of ``dde.delay_names`` or a mapping
        name -> delay (:meth:`~delaysusp.model.dde.LinearDDE.delays_vector`).
    count : int or None
        Number of rightmost roots with ``Im s >= 0`` (each conjugate pair
        once) to return.
    re_min : float, optional
        Also return every root with ``Re s >= re_min`` [1/s]. With
        ``count=None`` only these. ``re_min`` must be > ``-inf``.
    nodes : int, optional
        Fixed discretization size ``N``, no automatic choice or check (for
        convergence studies).
    max_nodes : int
        Largest ``N`` the automatic choice may reach.

    Returns
    -------
    CharacteristicRoots

    Notes
    -----
    ``N`` starts from the scale of the wanted roots (``0.6 |s| tau_max + 12``)
    and is raised by half until the wanted eigenvalues of the ``N``
    discretization match those of the next one within a relative ``1e-5``;
    Newton then polishes the finer ones to machine precision. Roots to which
    two eigenvalues converge are reported once.
    """
    dde = system if isinstance(system, LinearDDE) else dde_from_quasi_polynomial(system)
    if isinstance(tau, (bool, np.bool_)):
        raise ValueError(f"tau must be a finite number >= 0 [s], got {tau!r}")
    tau_arg, tau_eff = effective_delays(dde, tau)
    if count is None and re_min is None:
        raise ValueError("give count, re_min or both")
    if count is not None and (int(count) != count or count < 1):
        raise ValueError(f"count must be an integer >= 1, got {count!r}")
    if re_min is not None and not math.isfinite(re_min):
        raise ValueError(f"re_min must be finite, got {re_min!r}")
    if dde.is_single_delay:
        delays, tau = None, float(dde.delays_vector(tau)[0])
    else:
        given = dde.delays_vector(tau)
        delays = {k: float(v) for k, v in zip(dde.delay_names, given, strict=True)}
        tau = float(given.max())
    notes: list[str] = []

    if tau_eff == 0.0:
        ev = np.linalg.eigvals(dde.A + dde.B)
        wanted = _select(ev, count, re_min)
        used, converged = 0, True
    else:
        scale = root_scale(dde, tau_eff, re_min)
        if nodes is not None:
            used = int(nodes)
            wanted = _select(_eigvals(dde, tau_arg, used), count, re_min)
            converged = True
            notes.append(f"fixed discretization N = {used}, not checked")
        else:
            used = initial_nodes(scale, tau_eff, max_nodes)
            ev = _eigvals(dde, tau_arg, used)
            converged = False
            while True:
                finer = min(max_nodes, used + max(6, used // 2))
                if finer <= used:
                    break
                ev_f = _eigvals(dde, tau_arg, finer)
                w_coarse = _select(ev, count, re_min)
                w_fine = _select(ev_f, count, re_min)
                ok = _matched(w_fine, _upper(ev), 1.0 / tau_eff) and _matched(
                    w_coarse, _upper(ev_f), 1.0 / tau_eff
                )
                used, ev = finer, ev_f
                if ok:
                    converged = True
                    break
            wanted = _select(ev, count, re_min)
            if not converged:
                notes.append(
                    f"wanted eigenvalues still moving at N = {used} (max_nodes); "
                    "roots with large |Im s| tau may be inaccurate"
                )
                warnings.warn(notes[-1], RuntimeWarning, stacklevel=2)

    return _polished(dde, wanted, tau_arg, tau, count, re_min, used, converged, notes, delays)


def _polished(
    dde: LinearDDE, wanted, tau_arg, tau, count, re_min, used, converged, notes, delays
) -> CharacteristicRoots:
    """Newton-polish the ``wanted`` eigenvalues into the result (conjugates folded, sorted)."""
    refined, ok = newton_refine(dde, wanted, tau_arg)
    # a root polished away from its eigenvalue (to a neighbour) keeps the eigenvalue
    moved = np.abs(refined - wanted) > 1e-3 * (np.abs(wanted) + 1.0)
    if np.any(moved):
        notes.append(f"{int(moved.sum())} eigenvalue(s) kept unrefined: Newton left their basin")
        refined = np.where(moved, wanted, refined)
        ok = ok & ~moved
    refined = np.where(np.abs(refined.imag) <= 1e-13 * np.abs(refined), refined.real, refined)
    refined = np.where(refined.imag < 0, refined.conj(), refined)
    keep = _distinct(refined)
    refined, ok = refined[keep], ok[keep]
    order = np.argsort(-refined.real, kind="stable")
    refined, ok = refined[order], ok[order]
    if count is not None and re_min is None:
        refined, ok = refined[:count], ok[:count]
    res = backward_error(dde, refined, tau_arg) if refined.size else np.zeros(0)
    return CharacteristicRoots(
        tau=tau,
        roots=refined,
        residuals=res,
        nodes=used,
        converged=bool(converged and np.all(ok)),
        newton_converged=ok,
        notes=notes,
        delays=delays,
    )


def _continuation_start(dde: LinearDDE, tau, previous, count: int):
    """``(tau_arg, tau_eff, start)`` of a continuation from ``previous``, or ``None``: one
    positive delay and at least ``count`` finite starts."""
    tau_arg, tau_eff = effective_delays(dde, float(tau))
    if not dde.is_single_delay or tau_eff == 0.0:
        return None
    start = np.asarray(previous, dtype=complex)
    start = start[np.isfinite(start)]
    return None if start.size < count else (tau_arg, tau_eff, start)


def continued_roots(
    dde: LinearDDE, tau: float, previous, count: int, *, min_nodes: int = 0
) -> CharacteristicRoots | None:
    """The ``count`` rightmost roots at ``tau`` [s] continued from ``previous``, or ``None``.

    Newton's method starts from the roots at a nearby delay (``previous``); one
    eigensolve at the discretization :func:`characteristic_roots` starts from
    verifies the result: every wanted eigenvalue must lie within the same
    relative ``1e-5`` of a continued root, and every continued root among the
    ``count`` rightmost of an eigenvalue. Both sets are then the same, the
    discretization agrees with exact roots (not merely with a finer
    discretization, as in :func:`characteristic_roots`), and the eigenvalues
    are polished as there, so the roots agree with it to round-off. This saves
    the finer eigensolve, 3.4 times the cost of the first. ``None`` when the
    check fails (a root entered the set, Newton jumped branches): call
    :func:`characteristic_roots`. ``min_nodes``:
    discretise with at least this many nodes (a root locus passes the size that
    resolved the previous delay). One delay, ``tau > 0``, the quarter car's case.
    """
    begun = _continuation_start(dde, tau, previous, count)
    if begun is None:
        return None
    tau_arg, tau_eff, start = begun
    used = max(initial_nodes(root_scale(dde, tau_eff, None), tau_eff), min(min_nodes, MAX_NODES))
    ev = _eigvals(dde, tau_arg, used)
    wanted = _select(ev, count, None)
    tracked, ok = newton_refine(dde, start, tau_arg)
    if not np.all(ok):
        return None
    tracked = np.where(tracked.imag < 0, tracked.conj(), tracked)
    tracked = tracked[_distinct(tracked)]
    tracked = tracked[np.argsort(-tracked.real, kind="stable")][:count]
    scale = 1.0 / tau_eff
    if not (_matched(wanted, tracked, scale) and _matched(tracked, _upper(ev), scale)):
        return None
    return _polished(dde, wanted, tau_arg, float(tau), count, None, used, True, [], None)


def newton_continued_roots(
    dde: LinearDDE, tau: float, previous, count: int, *, qp: QuasiPolynomial | None = None
) -> CharacteristicRoots | None:
    """The ``count`` rightmost roots at ``tau`` [s] by Newton's method from ``previous`` alone.

    No eigensolve: each root of ``previous`` (at a nearby delay) is polished on
    ``det M(s) = 0`` at ``tau`` (Jacobi's formula, as in :func:`continued_roots`), so
    every returned root is an exact root to round-off. What Newton cannot see is a
    root that joins the ``count`` rightmost from the left; with ``qp``, the
    quasi-polynomial of ``dde`` (rank one), the argument principle counts the
    roots right of a line just left of the set (:func:`rhp_winding_count` of
    ``D(s + c)``) and the set is returned only if none is missing; the scalar
    Newton step on ``qp`` is used too. Without ``qp`` the caller must check the
    set otherwise. ``None`` when a Newton iteration did not converge, two starts
    reached the same root, a root moved by more than a tenth of its distance to
    the nearest other start (a branch jump) or the count disagrees. ``nodes`` of
    the result is 0: no discretization was used.
    """
    begun = _continuation_start(dde, tau, previous, count)
    if begun is None:
        return None
    tau_arg, tau_eff, start = begun
    if qp is not None:
        tracked, ok = _newton_quasi_polynomial(qp, start, tau_eff)
    else:
        tracked, ok = newton_refine(dde, start, tau_arg)
    if not np.all(ok):
        return None
    gap = np.abs(start[:, None] - start[None, :]) + np.diag(np.full(start.size, np.inf))
    nearest = np.minimum(gap.min(axis=1), np.abs(start - start.conj()) + (start.imag == 0) * 1e300)
    if np.any(np.abs(tracked - start) > 0.1 * nearest):
        return None
    tracked = np.where(np.abs(tracked.imag) <= 1e-13 * np.abs(tracked), tracked.real, tracked)
    tracked = np.where(tracked.imag < 0, tracked.conj(), tracked)
    if _distinct(tracked).size != tracked.size:
        return None
    tracked = tracked[np.argsort(-tracked.real, kind="stable")][:count]
    if qp is not None:
        # none missed: as many roots right of the set's edge as continued (argument principle)
        edge = float(tracked.real.min()) - 1e-3 * (float(np.abs(tracked).max()) + 1.0)
        found = int(np.where(np.abs(tracked.imag) > 0, 2, 1).sum())
        if rhp_winding_count(_shifted(qp, edge, tau_eff), tau_eff) != found:
            return None
    ok = np.ones(tracked.size, dtype=bool)
    res = backward_error(dde, tracked, tau_arg)
    return CharacteristicRoots(float(tau), tracked, res, 0, True, ok, [], None)


def _distinct(s: np.ndarray) -> np.ndarray:
    """Indices of the first of each group of (numerically) equal roots."""
    keep: list[int] = []
    for i, v in enumerate(s):
        if not any(abs(v - s[j]) <= 1e-9 * (abs(v) + 1.0) for j in keep):
            keep.append(i)
    return np.array(keep, dtype=int)


def _verified_unstable_count(dde: LinearDDE, tau, max_nodes: int) -> int | None:
    """Roots with ``Re s > 0`` from one coarse discretization, Newton, and the winding count.

    The eigenvalues of the starting discretization of :func:`characteristic_roots`
    (sized for every root within :func:`rhp_radius`) near or right of the axis are
    polished by Newton's method on ``det M(s)``, which makes them exact roots; the
    distinct ones with ``Re s > 0`` are counted. The finer discretization that
    would check the coarse one is replaced by an independent check, the argument
    principle on the exact quasi-polynomial (:func:`rhp_winding_count`): only a
    count both agree on is returned, else ``None`` (then the checked path runs).
    The finer eigensolve costs 3.4 times the coarse one. One delay of rank one.
    """
    if not dde.is_single_delay or dde.delayed_rank() != 1:
        return None
    tau_arg, tau_eff = effective_delays(dde, tau)
    if tau_eff == 0.0:
        return None
    from .quasipoly import quasi_polynomial_from_dde

    winding = rhp_winding_count(quasi_polynomial_from_dde(dde), tau_eff)
    if winding is None:
        return None
    margin = 1e-6 * max(1.0, 1.0 / tau_eff)
    scale = root_scale(dde, tau_eff, -margin)
    ev = _upper(_eigvals(dde, tau_arg, initial_nodes(scale, tau_eff, max_nodes)))
    # a coarse eigenvalue may sit a little left of its root: take a band left of the axis
    near = ev[(ev.real >= -0.05 * (np.abs(ev) + 1.0)) & (np.abs(ev) <= 1.5 * scale)]
    refined, ok = newton_refine(dde, near, tau_arg)
    refined = refined[ok & (np.abs(refined - near) <= 0.1 * (np.abs(near) + 1.0))]
    refined = np.where(refined.imag < 0, refined.conj(), refined)
    refined = refined[_distinct(refined)] if refined.size else refined
    unstable = refined[refined.real > 0]
    spectral = int(np.where(np.abs(unstable.imag) > 1e-13 * np.abs(unstable), 2, 1).sum())
    return spectral if spectral == winding else None


def _unstable_roots(dde: LinearDDE, tau, max_nodes: int) -> CharacteristicRoots:
    tau_max = (
        float(np.max(dde.delays_vector(tau))) if np.ndim(tau) or isinstance(tau, dict) else tau
    )
    margin = 1e-6 * max(1.0, 1.0 / tau_max) if tau_max > 0 else 1e-6
    return characteristic_roots(dde, tau, count=1, re_min=-margin, max_nodes=max_nodes)


def count_unstable_roots(
    system: LinearDDE | QuasiPolynomial, tau, *, max_nodes: int = MAX_NODES
) -> int:
    """Number of characteristic roots with ``Re s > 0`` (with conjugates), spectral method.

    Every such root lies in the disc of :func:`rhp_radius`; the wanted set is
    all roots with ``Re s >= -1e-9 scale`` and the discretization is checked on
    it, so none is missed, as long as it converges (:func:`spectral_unstable_count`
    says when it does not).
    """
    dde = system if isinstance(system, LinearDDE) else dde_from_quasi_polynomial(system)
    fast = _verified_unstable_count(dde, tau, max_nodes)
    if fast is not None:
        return fast
    return _unstable_roots(dde, tau, max_nodes).unstable_count


def spectral_unstable_count(
    system: LinearDDE | QuasiPolynomial, tau, *, max_nodes: int = MAX_NODES
) -> int | None:
    """:func:`count_unstable_roots`, or ``None`` where the spectral method cannot resolve it.

    ``None`` when the discretization the delay needs exceeds ``max_nodes``
    (known from :func:`required_nodes`, nothing is computed) or did not
    converge: a count that cannot be stood behind is not given.
    """
    dde = system if isinstance(system, LinearDDE) else dde_from_quasi_polynomial(system)
    if not resolvable(dde, tau, re_min=-1.0, max_nodes=max_nodes):
        return None
    fast = _verified_unstable_count(dde, tau, max_nodes)
    if fast is not None:
        return fast
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        res = _unstable_roots(dde, tau, max_nodes)
    return res.unstable_count if res.converged else None
