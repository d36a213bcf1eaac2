"""The batched RK4 delay kernel: many runs at once, generated per operator pattern.

:func:`rk4_batch` advances ``R`` runs that share one node grid, one input
and one set of delays (a sweep over gains, dampers or histories) in lock
step. Its code is generated from the same template as the one-run kernel
(:func:`delaysusp.simulation._codegen.batch_source`): the step bookkeeping
(first same as last, the interval search and Hermite weights of each delayed
lookup, the iterations of a step longer than a delay) runs once per step for
all runs, and each stage is a loop over the runs of straight-line scalar code
that LLVM vectorises (AVX2: four runs per instruction). A single run goes
through :mod:`delaysusp.simulation._kernel_single` instead. The algorithm is
described in :mod:`delaysusp.simulation.integrate`; the plain-numpy
reference path there implements the same steps independently, and the tests
compare the two.

Equations
---------
``x' = A x + B x_d + E w + sum_j b_force_j F_j(law_j, params_j, x, x_d)``, with
``x_d = x(t - tau)`` and outputs
``y = C x + C_d x_d + D w + sum_j d_force_j F_j``. With ``K`` delays ``B = [B_1 ... B_K]``
(shape ``(n, K n)``) and ``C_d = [C_1 ... C_K]`` act on the stacked delayed
state ``x_d = [x(t - tau_1); ...; x(t - tau_K)]``: one sparse product, and for
``K = 1`` the very same arithmetic as a single delay. Each force law reads the
block of its own delay (``ForceLaw.delay``; the current state for a zero
delay) through its rows of the operator. Law codes are the members of
:class:`~delaysusp.simulation.force_law.ForceLawKind` (``params`` layout):

``NONE = 0``
    ``F = 0`` (the :class:`~delaysusp.model.quarter_car.LinearDDE` case).
``CLIPPED_LINEAR = 1``
    ``F = clip(g_d . x_d + g . x, f_min, f_max)``;
    ``params = [f_min, f_max, g_d (n), g (n)]``. With infinite bounds and
    ``g = 0`` this is ``B = b_force g_d^T`` (tests check the equality).
``SEMIACTIVE = 2``
    Semi-active band evaluated entirely on the *delayed* state (a controller
    that clips its own delayed command): ``F* = g_d . x_d``, relative velocity
    ``v = r . x_d``; if ``F* v <= 0`` it gives ``c_min v``, else
    ``F = clip(F*, c_min v, c_max v)``. With a delay this is NOT passive: the
    current relative velocity may have changed sign, so the damper can do
    positive work. The control laws of :mod:`delaysusp.model.control_laws` use
    ``PASSIVE``/``ONOFF`` instead;
    ``params = [c_min, c_max, g_d (n), r (n)]`` (skyhook: ``g_d`` picks
    ``c_sky z2'``; groundhook: ``-c_gnd z1'``).
``PASSIVE = 3``
    Delayed linear demand realised by a passive damper at the *current*
    relative velocity: ``F* = g_d . x_d``, ``v = r . x``,
    ``F = clip(F*, c_min v, c_max v)`` (bounds sorted by the sign of ``v``;
    ``F = 0`` when ``v = 0``, so ``c_max = inf`` is allowed). Hence
    ``F v >= c_min v^2 >= 0``: the damper never does positive work.
    ``params = [c_min, c_max, g_d (n), r (n)]``.
``ONOFF = 4``
    On-off switching with a delayed decision: ``sigma = s . x_d``,
    ``v_d = r . x_d``; demand ``F* = c_max v_d`` if ``sigma v_d > 0`` else
    ``c_min v_d``; realised as in ``PASSIVE`` at the current ``v = r . x``.
    ``params = [c_min, c_max, s (n), r (n)]`` (on-off skyhook: ``s`` picks ``z2'``).

The operator ``[A | B | E | b_force]`` (and the outputs' and law inputs' rows) is built
once by :mod:`delaysusp.simulation._operator`; the laws are
:func:`delaysusp.simulation._laws.law_force`, compiled into each generated kernel. A new law adds one
branch there, its input rows in ``law_inputs`` and a member of ``ForceLawKind``;
nothing in the loop changes.
"""

from __future__ import annotations

import threading

import numpy as np

from . import _codegen
from ._operator import Operator
from ._pypath import COST_PER_TERM

__all__ = ["rk4_batch", "pattern", "PATH"]

#: ``None``: the compiled kernel when numba's cache holds it (or this process loaded it);
#: else, while the batches of this process so far would cost less uncompiled than the
#: compile (``integrate.COMPILE_BUDGET``), each run through the uncompiled one-run kernel
#: of the same source, and the compile after that. ``"compiled"`` or ``"uncompiled"`` force
#: a path (tests, benchmarks).
#:
#: Why no background compile: tried (a child process compiling while the runs went on
#: uncompiled), a cold 10,000-run batch took 44-66 s against 18-26 s compiling first,
#: alternating, load 4-5 on the 2 cores: the uncompiled runs did 2-3 % of the work and
#: took the core the compile needed.
PATH: str | None = None


def pattern(n, K, m, p, laws, sr, sc, yr, yc, ur, uc) -> Operator:
    """The :class:`Operator` of a batch's union pattern (ones where any run has a nonzero).

    Its nonzeros, row-major, are the triplets' order, so the batch's values
    ``[sv; yv; uv; c0; c1]`` are in the order of :func:`delaysusp.simulation._codegen.values`.
    """
    J = int(np.size(laws))
    nz = n + K * n + m + J
    mats = []
    for rows, cols, count in ((sr, sc, n), (yr, yc, p), (ur, uc, 3 * J)):
        M = np.zeros((count, nz))
        M[np.asarray(rows, dtype=np.int64), np.asarray(cols, dtype=np.int64)] = 1.0
        mats.append(M)
    codes = np.asarray(laws, dtype=np.int64).reshape(J)
    return Operator(n, K, m, p, J, *mats, codes, np.zeros(J), np.zeros(J))


def rk4_batch(
    sr, sc, sv, yr, yc, yv, ur, uc, uv, laws, c0, c1,
    taus, t, ws, wm, we, phi, bound, X, Fs, Fe, Y, store, sumsq, peak, steps, diverged,
):  # fmt: skip
    """RK4 of ``R`` runs over the node grid ``t``; see :func:`delaysusp.simulation.integrate.integrate_dde`.

    Parameters
    ----------
    sr, sc, sv, yr, yc, yv, ur, uc, uv : ndarray
        State, output and law-input rows on ``z = [x; x_d; w; F]`` as triplets
        ``(rows, cols, values)``, values of shape (nnz, R)
        (:func:`delaysusp.simulation._operator.stack`).
    laws : ndarray of int (J,)
        Force law codes; ``c0``, ``c1`` (J, R) their bounds per run.
    taus : ndarray (K,)
        Either one delay ``>= 0`` or ``K >= 1`` distinct delays all ``> 0`` [s].
    t : ndarray (N+1,)
        Node times [s]; ``ws``, ``wm``, ``we`` (N, m) the inputs at each step's
        start (right limit), midpoint and end (left limit), shared by the runs.
    phi : ndarray (n, R)
        Constant past per run.
    bound : float
        Divergence threshold on ``|x_k|``.
    X : ndarray (N+1, n, R) or (M, n, R)
        Filled with the states at the nodes; ``Fs``/``Fe`` (N, n, R) with ``x'``
        at the start (right limit) and end (left limit) of each step. With
        ``M`` rows (``Fs``, ``Fe`` too) a ring: node ``i`` in row ``i % M``, enough
        for the delays' reach (:func:`delaysusp.simulation.integrate.ring_rows`), ``Y``
        (N+1, p, R) with the outputs at the nodes when ``store``, else (1, p, R).
    sumsq, peak : ndarray (p, R)
        Filled with ``int y^2 dt`` (Simpson per step) and ``max |y|``.
    steps, diverged : ndarray (R,)
        Filled with the steps completed and whether the run stopped because a
        state left ``|x_k| <= bound`` or became non-finite at node ``steps + 1``.

    Notes
    -----
    The kernel of the batch's union pattern is compiled once per pattern
    and kept in numba's cache (:func:`delaysusp.simulation._codegen.compiled_kernel`);
    while it is not cached and the work is smaller than the compile, the runs
    go one by one through the uncompiled one-run kernel (:data:`PATH`).
    A run that diverges stops counting (its indices are those of the steps
    before) and goes on from zero so that it stays finite while the others
    go on; the kernel returns when every run has stopped.
    """
    n, R = X.shape[1], X.shape[2]
    N = t.size - 1
    taus = np.ascontiguousarray(taus, dtype=float)
    op = pattern(n, taus.size, ws.shape[1], sumsq.shape[0], laws, sr, sc, yr, yc, ur, uc)
    vals = np.ascontiguousarray(np.concatenate([sv, yv, uv, c0, c1], axis=0), dtype=float)
    phi = np.ascontiguousarray(np.broadcast_to(phi, (n, R)), dtype=float)
    if not store and Y.shape[0] != 1:
        raise ValueError("without store, Y holds one row: shape (1, p, R)")
    delay = bool(np.min(taus) > 0.0)
    w = tuple(np.ascontiguousarray(a, dtype=float) for a in (ws, wm, we))
    args = (vals, taus, t, *w, phi, float(bound), X, Fs, Fe, Y, bool(store), sumsq, peak, steps)
    uncompiled = PATH == "uncompiled"
    if PATH is None and _codegen.loaded(op, delay) is None and not _codegen.is_cached(op, delay):
        cost = R * N * vals.shape[0] * COST_PER_TERM
        with _lock:  # the uncompiled work of this process so far, and this batch's
            uncompiled = _spent[0] + cost <= _compile_budget()  # sooner done than compiled
            _spent[0] += cost if uncompiled else 0.0
    if uncompiled:
        _run_uncompiled(op, *args)
    else:
        _run_compiled(op, delay, *args)
    diverged[:] = steps < N


def _compile_budget() -> float:
    from .integrate import COMPILE_BUDGET

    return COMPILE_BUDGET


def _run_compiled(op, delay, vals, taus, t, ws, wm, we, phi, bound, X, Fs, Fe, Y, store,
                  sumsq, peak, steps):  # fmt: skip
    """The generated batched kernel of the pattern (compiled once, then from numba's cache)."""
    past = np.ascontiguousarray(np.stack([phi, phi]))  # the constant past as one interval
    zf = np.zeros((1,) + phi.shape)
    kernel = _codegen.compiled_kernel(op, batch=delay)
    kernel(vals, taus, t, ws, wm, we, past, zf, bound, X, Fs, Fe, Y, sumsq, peak, steps)


def _run_uncompiled(op, vals, taus, t, ws, wm, we, phi, bound, X, Fs, Fe, Y, store,
                sumsq, peak, steps):  # fmt: skip
    """The runs one by one through the uncompiled one-run kernel of the same pattern.

    :func:`delaysusp.simulation._codegen.source` of the batch's union pattern
    reads the values in the batch's order, so each run takes its column of
    ``vals`` as it is; the same arithmetic as the batched kernel, run by run.
    """
    kernel = _codegen.python_kernel(op)
    n, p, N = op.n, op.p, t.size - 1
    tl, taul = t.tolist(), taus.tolist()
    wl = [a.ravel().tolist() for a in (ws, wm, we)]
    for q in range(vals.shape[1]):
        Xl, Fsl, Fel = [0.0] * ((N + 1) * n), [0.0] * (N * n), [0.0] * (N * n)
        Yl = [0.0] * ((N + 1) * p if store else p)
        s2, pk = [0.0] * p, [0.0] * p
        st, _ = kernel(
            vals[:, q].tolist(), taul, tl, *wl, phi[:, q].tolist(), bound, Xl, Fsl, Fel, Yl,
            store, s2, pk,
        )  # fmt: skip
        steps[q], sumsq[:, q], peak[:, q] = st, s2, pk
        for full, flat, rows in ((X, Xl, N + 1), (Fs, Fsl, N), (Fe, Fel, N)):
            nodes = np.arange(max(0, rows - full.shape[0]), rows)  # a ring keeps the last
            full[nodes % full.shape[0], :, q] = np.array(flat).reshape(rows, n)[nodes]
        if store:
            Y[:, :, q] = np.array(Yl).reshape(N + 1, p)


_lock = threading.Lock()
_spent = [0.0]  # estimated seconds of batches run uncompiled in this process
