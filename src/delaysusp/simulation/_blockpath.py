"""The uncompiled path for linear runs: the same RK4 delay scheme, a block of steps per numpy call.

For a linear system (no force law) every quantity of one RK4 step is affine
in the step's start state: with ``u1 = B d(t_i - tau) + E w_s``,
``u2 = B d(t_i + h/2 - tau) + E w_m`` and ``u4 = B d(t_{i+1} - tau) + E w_e``
(``d`` the Hermite interpolant of the history, ``B d`` summed over the delays),
the stages ``k1 = A x + u1``, ``k2 = A (x + h/2 k1) + u2``, ``k3 = A (x + h/2 k2)
+ u2``, ``k4 = A (x + h k3) + u4`` give

    x_{i+1} = R x_i + S1 u1 + S2 u2 + S4 u4,

``R = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24`` and ``S1, S2, S4`` polynomials
in ``hA`` (:func:`_step_maps`, built by running the stages on matrices). While
every delayed time of a step lies before the first step of a block (steps up
to a delay long), the ``u`` of the whole block are known from finished
history, and the block's states follow from its first by one matrix product
with the block Toeplitz matrix of the powers of ``R``.

This is the scheme of :mod:`delaysusp.simulation._codegen` (the same Hermite
weights, :func:`delaysusp.simulation._scheme.hermite_weights`, the same
interval search, the same first-same-as-last derivatives ``Fs``/``Fe``, the same
outputs and Simpson sums), evaluated in another order: it agrees with it to
rounding (``tests/test_blockpath.py`` holds it to both the generated path and
the method-of-steps reference). It serves the runs it can (no force law, every
delay at least a step long and positive) and returns ``None`` for the others,
which the generated code runs. Why it exists: a single short run of the CLI
costs the plain-Python generated code about 35 us a step (0.25 s for the
paper's 5 s bump) and the compiled kernel 0.3-0.5 s of numba import and cache
load; this path runs it in tens of milliseconds with numpy alone.
"""

from __future__ import annotations

import numpy as np

from ._operator import Operator
from ._scheme import hermite_weights

__all__ = ["integrate_blocks", "applies", "cost", "MAX_BLOCK", "MIN_BLOCK"]

#: Most steps per block: the block's Toeplitz product costs ``(m n)^2`` multiply-adds
#: per block of ``m`` steps (``m n^2`` a step) and as many bytes times 8 to keep, so a
#: block holds at most ``MAX_BLOCK_ROWS / n`` steps (48 for the quarter car, 18 for 14 states).
MAX_BLOCK = 48
MAX_BLOCK_ROWS = 256
#: Steps whose lengths differ by less than this (relative) share one step map:
#: the uniform steps ``t_{i+1} - t_i`` differ by rounding (~1e-12 of h at t = 5 s).
_SAME_STEP = 1e-9

# RK4 stages: (fraction of h from the previous stage, which input u the stage adds).
_STAGES = ((0.0, 0), (0.5, 1), (0.5, 1), (1.0, 2))
_WEIGHTS = (1.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0, 1.0 / 6.0)


def _step_maps(a: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``R`` (Q, n, n) and ``S`` (Q, 3, n, n) of ``x+ = R x + sum_q S_q u_q`` for each step ``h`` (Q,).

    The RK4 stages run on matrices: each stage value is held as its
    coefficients of ``[x, u1, u2, u4]`` (module docstring).
    """
    n = a.shape[0]
    h = np.asarray(h, dtype=float)[:, None, None, None]  # (Q, 1, 1, 1)
    eye = np.eye(n)
    start = np.zeros((1, 4, n, n))
    start[0, 0] = eye
    acc = np.broadcast_to(start, (h.shape[0], 4, n, n)).copy()
    prev = np.zeros_like(acc)
    for (frac, slot), weight in zip(_STAGES, _WEIGHTS, strict=True):
        k = a @ (start + frac * h * prev)  # A times the stage's argument x + frac h k_prev
        k[:, 1 + slot] += eye
        acc += h * weight * k
        prev = k
    return acc[:, 0], acc[:, 1:]


def _block_maps(r: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray]:
    """``P`` (m n, n) of ``R^1 .. R^m`` and the block Toeplitz ``T`` (m n, m n) of ``R^(a-b)``."""
    n = r.shape[0]
    if m == 1:
        return r, np.eye(n)
    powers = np.empty((m + 1, n, n))
    powers[0] = np.eye(n)
    for k in range(1, m + 1):
        powers[k] = r @ powers[k - 1]
    lag = np.arange(m)[:, None] - np.arange(m)[None, :]
    blocks = np.where((lag >= 0)[:, :, None, None], powers[np.clip(lag, 0, m)], 0.0)
    toeplitz = blocks.transpose(0, 2, 1, 3).reshape(m * n, m * n)
    return powers[1:].reshape(m * n, n), toeplitz


#: Steps whose history lookups are prepared together (bounds the work arrays).
_CHUNK = 2048
#: Shortest mean block [steps] worth a numpy call per block; shorter delays run
#: faster in the generated code.
MIN_BLOCK = 8


def _lookups(t, th, taus, lo, hi, rows):
    """Hermite lookups of steps ``lo .. hi-1`` at their start, midpoint and end, for every delay.

    Returns ``index`` (3, K, 4, L) into the stacked history ``[X; Fs; Fe; phi]``
    (``rows`` rows each, then the constant past ``phi``) and ``weight`` (3, K, 4,
    L): ``x(sd) = sum_i weight_i history[index_i]``; a time in the constant past
    ``sd <= t_0`` reads the ``phi`` row with weight 1.
    """
    queries = (t[lo:hi], th[lo:hi], t[lo + 1 : hi + 1])
    L, K = hi - lo, len(taus)
    index = np.zeros((3, K, 4, L), dtype=np.int64)
    weight = np.zeros((3, K, 4, L))
    for q, times in enumerate(queries):
        for k, tau in enumerate(taus):
            sd = times - tau
            hist = sd <= t[0]
            j = np.where(hist, 0, np.searchsorted(t, sd, side="left") - 1)
            hj = t[j + 1] - t[j]
            w = np.array(hermite_weights((sd - t[j]) / hj, hj))
            # x(sd) = w00 X_j + w10 Fs_j + w01 X_{j+1} + w11 Fe_j
            index[q, k] = np.where(hist, 3 * rows, (j, rows + j, j + 1, 2 * rows + j))
            weight[q, k] = np.where(hist, np.array([1.0, 0.0, 0.0, 0.0])[:, None], w)
    return index, weight


#: Measured cost of this path per step and state [s] (about 8 us a step for the
#: quarter car, 19 us for the 14-state full car; for the choice of path).
COST_PER_STATE = 1.5e-6


def applies(op: Operator, taus, longest_step: float) -> bool:
    """Whether :func:`integrate_blocks` takes the run: no force law, every delay > 0 and
    at least :data:`MIN_BLOCK` of the longest step ``longest_step`` [s]."""
    taus = np.asarray(taus, dtype=float)
    return bool(
        op.J == 0 and op.K > 0 and np.all(taus > 0.0)
        and float(np.min(taus)) >= MIN_BLOCK * longest_step
    )  # fmt: skip


def cost(op: Operator, steps: int) -> float:
    """Estimated seconds this path takes for ``steps`` steps of ``op``."""
    return steps * COST_PER_STATE * (op.n + 2)


def integrate_blocks(op: Operator, taus, grid, phi, bound: float, store: bool):
    """One run as :func:`delaysusp.simulation._pypath.integrate_python`, or ``None`` if it cannot.

    ``None`` for runs with force laws, a zero delay, or delays shorter than
    :data:`MIN_BLOCK` steps (the generated code is faster there, and runs a
    step longer than a delay with its own interpolant). Returns
    ``(X, Y, sumsq, peak, steps, diverged)``.
    """
    taus = np.asarray(taus, dtype=float)
    t, _, _, ws, wm, we = grid
    n, K, m_in, p, N = op.n, op.K, op.m, op.p, t.size - 1
    hs = np.diff(t)
    if not applies(op, taus, float(np.max(hs))):
        return None
    th = t[:-1] + 0.5 * hs
    # The last history row any step needs: its end query t_{i+1} - tau, interval j, row j + 1.
    need = np.zeros(N, dtype=np.int64)
    for tau in taus:
        sd = t[1:] - tau
        need = np.maximum(need, np.where(sd <= t[0], 0, np.searchsorted(t, sd, side="left")))
    if np.any(need > np.arange(N)):
        return None
    a = op.state[:, :n]
    b = np.stack([op.state[:, n + k * n : n + (k + 1) * n] for k in range(K)])  # (K, n, n)
    e = op.state[:, n + K * n : n + K * n + m_in]
    c = op.output[:, :n]
    cd = np.stack([op.output[:, n + k * n : n + (k + 1) * n] for k in range(K)])  # (K, p, n)
    d = op.output[:, n + K * n : n + K * n + m_in]
    w3 = [np.asarray(w, dtype=float).reshape(N, m_in) for w in (ws, wm, we)]  # no copies
    longest = max(1, min(MAX_BLOCK, MAX_BLOCK_ROWS // n))
    # Steps of equal length (to rounding) share a step map.
    h0 = float(np.median(hs))
    key = np.rint(hs / (h0 * _SAME_STEP)).astype(np.int64)
    classes, cls = np.unique(key, return_inverse=True)
    cls = cls.ravel()
    class_h = np.bincount(cls, weights=hs) / np.bincount(cls)
    r_maps, s_maps = _step_maps(a, class_h)  # (classes, n, n), (classes, 3, n, n)
    cuts = np.union1d(np.flatnonzero(np.diff(cls)) + 1, np.arange(_CHUNK, N, _CHUNK))
    block_cache: dict[tuple[int, int], tuple[np.ndarray, np.ndarray]] = {}
    starts = np.arange(N)
    reach = np.searchsorted(need, starts, side="right")  # first step needing a row past i0
    next_cut = np.append(cuts, N)[np.searchsorted(cuts, starts, side="right")]
    del starts

    rows = N + 1
    hist = np.zeros((3 * rows + 1, n))  # [X; Fs; Fe; phi]: one table for the Hermite gathers
    X, Fs, Fe = hist[:rows], hist[rows : 2 * rows], hist[2 * rows : 3 * rows]
    X[0] = hist[-1] = phi
    b_t, cd_t = b.transpose(0, 2, 1), cd.transpose(0, 2, 1)  # (K, n, n), (K, n, p)
    # S_1, S_2, S_4 side by side: g = [u1 u2 u4] @ s_stack (one product per block)
    s_stack = s_maps.transpose(0, 1, 3, 2).reshape(s_maps.shape[0], 3 * n, n)

    def delayed(index, weight, into):
        """``sum_k M_k x_k(sd)`` (3, L, r) for the transposed delay matrices ``into`` (K, n, r)."""
        vals = np.sum(weight[..., None] * hist[index], axis=2)  # (3, K, L, n)
        out = vals[:, 0] @ into[0]
        for k in range(1, K):
            out += vals[:, k] @ into[k]
        return out

    chunk = None
    i0 = 0
    steps, diverged = N, False
    while i0 < N:
        if chunk is None or i0 >= chunk[1]:
            hi = min(N, i0 + _CHUNK)
            index, weight = _lookups(t, th, taus, i0, hi, rows)
            known = np.stack([w[i0:hi] @ e.T for w in w3])  # (3, L, n): E w at the stage times
            chunk = (i0, hi, index, weight, known)
        c0, c1, index, weight, known = chunk
        i1 = min(int(reach[i0]), i0 + longest, int(next_cut[i0]), c1)
        lo, hi = i0 - c0, i1 - c0
        u = known[:, lo:hi] + delayed(index[..., lo:hi], weight[..., lo:hi], b_t)
        # u: (3, L, n), the u1, u2, u4 of each step
        q = int(cls[i0])
        mlen = i1 - i0
        if (q, mlen) in block_cache:
            pw, toeplitz = block_cache[(q, mlen)]
        else:
            pw, toeplitz = _block_maps(r_maps[q], mlen)
            if mlen == longest or not block_cache:  # keep the common blocks' maps only
                block_cache[(q, mlen)] = pw, toeplitz
        g = u.transpose(1, 0, 2).reshape(mlen, 3 * n) @ s_stack[q]
        xs = (pw @ X[i0] + toeplitz @ g.ravel()).reshape(mlen, n)
        X[i0 + 1 : i1 + 1] = xs
        Fs[i0:i1] = X[i0:i1] @ a.T + u[0]
        Fe[i0:i1] = xs @ a.T + u[2]
        if not np.abs(xs).max() <= bound:  # also true for a NaN
            bad = ~np.all(np.abs(xs) <= bound, axis=1)
            steps, diverged = i0 + int(np.argmax(bad)), True
            break
        i0 = i1

    # Outputs at each step's start, midpoint and end, and their Simpson sums, from the final history.
    Y = np.zeros((N + 1, p) if store else (1, p))
    sumsq = np.zeros(p)
    peak = np.zeros(p)
    for lo in range(0, steps, _CHUNK):
        hi = min(steps, lo + _CHUNK)
        index, weight = _lookups(t, th, taus, lo, hi, rows)
        yd = delayed(index, weight, cd_t) + np.stack([w[lo:hi] @ d.T for w in w3])
        h = hs[lo:hi, None]
        xm = 0.5 * (X[lo:hi] + X[lo + 1 : hi + 1]) + 0.125 * h * (Fs[lo:hi] - Fe[lo:hi])
        ys = X[lo:hi] @ c.T + yd[0]
        ym = xm @ c.T + yd[1]
        ye = X[lo + 1 : hi + 1] @ c.T + yd[2]
        sumsq += np.sum(h / 6.0 * (ys * ys + 4.0 * ym * ym + ye * ye), axis=0)
        peak = np.maximum(peak, np.max(np.abs(np.concatenate([ys, ym, ye])), axis=0))
        if store:
            Y[lo:hi] = ys
            Y[hi] = ye[-1]
    return X.copy(), Y, sumsq, peak, steps, diverged
