"""The one-run RK4 delay kernel as straight-line code generated from the operator's pattern.

One source per sparsity pattern of :mod:`delaysusp.simulation._operator`
(which entries of the state, output and law rows are nonzero, the law codes,
the shape): every stage of a step is written out, each state, delayed state,
input and force is a local scalar, each row of the operator one expression over
those locals, and only the delayed components the operator reads are
interpolated. The operator's values come in one array and are read into
locals once. The step bookkeeping (first same as last, steps iterated when a
delay is shorter than the step, the interval search of each delayed lookup,
Simpson's rule for ``int y^2 dt``) is written here once, in :func:`source`.

That one source is both paths of a single run:

* **uncompiled** (:func:`python_kernel`): ``exec`` of the source, called on
  Python lists (no numba import, no compile; the CLI's short runs);
* **compiled** (:func:`compiled_kernel`): the same source written to a file in
  :func:`kernel_dir` and compiled by ``numba.njit(cache=True)``, so that a
  pattern compiles once per installation and later processes load it from
  numba's cache. The file name carries a hash of the pattern and of the
  sources it is built from (this module, :mod:`._laws`, :mod:`._scheme`), so
  a change of the equations gives a new file, never a stale cache.

The batched kernel (:func:`batch_source`, called by
:func:`delaysusp.simulation._kernel.rk4_batch`) is generated from the same
template (:class:`_Template`: the operator rows as expressions, the force
laws, the interval search of each delayed lookup, the RK4 stages of
:data:`STAGES`): the step's bookkeeping once per step for all runs, the
arithmetic in loops over the runs (run index innermost) that LLVM vectorises.
Measured on the quarter car (2 cores shared, load 3): 55-60 ns per run and
step against 101 for the former hand-written batch kernel; compiling its
pattern takes 12-20 s.

Both call the same :func:`delaysusp.simulation._laws.law_force` and
:func:`delaysusp.simulation._scheme.hermite_weights` (compiled as numba
functions of scalar arguments only, which LLVM inlines: no reference
counting; numba's own ``inline="always"`` made the compile slower, not the
kernel faster). Compiling a pattern takes numba's Python-level passes about
one millisecond per operation of the source: measured 14-18 s for the quarter
car and 50-100 s for a 14-state system, under a load of 6-12 on the 2 cores. Why
straight-line scalar code: the array-indexed kernel spent half its samples in
reference counting of arrays passed to inlined helpers and of row views, and a
hand-inlined scalar kernel ran 4.2-4.5x faster (issue 14).
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import re
import sys
import threading
from pathlib import Path

import numpy as np

from . import _laws, _scheme
from ._operator import Operator

__all__ = [
    "source",
    "batch_source",
    "values",
    "python_kernel",
    "compiled_kernel",
    "is_cached",
    "loaded",
    "write_module",
    "kernel_dir",
]

_FUNC = "rk4"
_BATCH_FUNC = "rk4b"
_python: dict[str, object] = {}
_compiled: dict[str, object] = {}
_lock = threading.Lock()


def _pattern(op: Operator) -> tuple:
    """What the source depends on: shape, law codes and nonzero positions (not their values)."""
    return (
        op.n,
        op.K,
        op.m,
        op.p,
        tuple(op.laws.tolist()),
        *(
            tuple(map(tuple, np.argwhere(M != 0).tolist()))
            for M in (op.state, op.output, op.law_rows)
        ),
    )


def _key(op: Operator) -> str:
    h = hashlib.sha1(repr(_pattern(op)).encode())
    for mod in (sys.modules[__name__], _laws, _scheme):
        h.update(Path(mod.__file__).read_bytes())
    return h.hexdigest()[:20]


def values(op: Operator) -> np.ndarray:
    """The kernel's value array: state, output and law-row nonzeros (row-major), then bounds."""
    parts = [M[M != 0] for M in (op.state, op.output, op.law_rows)]
    return np.ascontiguousarray(np.concatenate([*parts, op.c0, op.c1]), dtype=float)


#: The RK4 stages after ``k1``: the stage state ``x + a h k_prev`` (``a`` as source text),
#: the stage time, and the tag of its delayed state and input (``m`` midpoint, ``e`` end).
STAGES = (("0.5 * ", "th", "m"), ("0.5 * ", "th", "m"), ("", "t1", "e"))


class _Template:
    """What both kernels' sources share: the operator's rows as expressions on named locals.

    ``v<e>`` are the operator's values in the order of :func:`values` (then
    ``c0_<j>``, ``c1_<j>``, the laws' bounds); ``used`` the delayed components
    the operator reads (only those are interpolated).
    """

    def __init__(self, op: Operator):
        self.op = op
        self.n, self.K, self.m, self.p, self.J = op.n, op.K, op.m, op.p, op.J
        self.nd = self.K * self.n
        self.L: list[str] = []
        rows_of: list[list[list[tuple[int, str]]]] = []
        e = 0
        for M in (op.state, op.output, op.law_rows):
            rows = []
            for r in range(M.shape[0]):
                terms = []
                for c in np.flatnonzero(M[r]):
                    terms.append((int(c), f"v{e}"))
                    e += 1
                rows.append(terms)
            rows_of.append(rows)
        self.e = e
        self.state_rows, self.output_rows, self.law_rows = rows_of
        n, nd = self.n, self.nd
        self.used = sorted(
            {c - n for rows in rows_of for terms in rows for c, _ in terms if n <= c < n + nd}
        )

    def emit(self, depth: int, text: str) -> None:
        self.L.append("    " * depth + text)

    def expr(self, terms, x: str, d: str, w: str) -> str:
        n, nd, m = self.n, self.nd, self.m

        def name(c: int) -> str:
            if c < n:
                return f"{x}{c}"
            if c < n + nd:
                return f"{d}{c - n}"
            if c < n + nd + m:
                return f"{w}{c - n - nd}"
            return f"F{c - n - nd - m}"

        return " + ".join(f"{v} * {name(c)}" for c, v in terms) if terms else "0.0"

    def evaluate(self, depth, x, d, w, kout=None, yout=None):
        """Forces, then the state rows into kout<r> and/or the output rows into yout<r>."""
        first_force = self.n + self.nd + self.m
        if (kout and any(c >= first_force for t in self.state_rows for c, _ in t)) or (
            yout and any(c >= first_force for t in self.output_rows for c, _ in t)
        ):
            for j in range(self.J):
                u = ", ".join(self.expr(self.law_rows[3 * j + a], x, d, w) for a in range(3))
                code = int(self.op.laws[j])
                self.emit(depth, f"F{j} = law_force({code}, c0_{j}, c1_{j}, {u})")
        if kout:
            for r in range(self.n):
                self.emit(depth, f"{kout}{r} = {self.expr(self.state_rows[r], x, d, w)}")
        if yout:
            for r in range(self.p):
                self.emit(depth, f"{yout}{r} = {self.expr(self.output_rows[r], x, d, w)}")

    def delays_read(self):
        """``(delay, [(k, c)])``: per delay, the used delayed components ``k`` and their state ``c``."""
        n = self.n
        for dly in range(self.K):
            ks = [(k, k - dly * n) for k in self.used if dly * n <= k < (dly + 1) * n]
            if ks:
                yield dly, ks

    def locate(self, depth, s: str, icur: str, body) -> None:
        """Per delay read: ``sd = s - tau``, then the interval search from ``js<delay>``.

        The search and the Hermite weights are the step bookkeeping both kernels
        share; ``body(depth, dly, ks, past)`` writes what follows (``past``: the
        branch where ``sd`` lies in the constant past).
        """
        for dly, ks in self.delays_read():
            self.emit(depth, f"sd = {s} - tau{dly}")
            self.emit(depth, "if sd <= t_first:")
            body(depth + 1, dly, ks, True)
            self.emit(depth, "else:")
            self.emit(depth + 1, f"j = js{dly}")
            self.emit(depth + 1, f"while j < {icur} and t[j + 1] < sd:")
            self.emit(depth + 2, "j += 1")
            self.emit(depth + 1, f"js{dly} = j")
            self.emit(depth + 1, "tj = t[j]")
            self.emit(depth + 1, "hj = t[j + 1] - tj")
            body(depth + 1, dly, ks, False)


def source(op: Operator) -> str:
    """Python source of ``rk4(vals, taus, t, ws, wm, we, phi, bound, X, Fs, Fe, Y, store, sumsq, peak)``.

    Arrays are flat (row-major): ``t`` (N+1), ``ws, wm, we`` (N m), ``phi`` (n),
    ``X`` ((N+1) n), ``Fs, Fe`` (N n), ``Y`` ((N+1) p, or p when not
    ``store``), ``sumsq, peak`` (p). Returns ``(steps, diverged)``; the scheme
    is that of :mod:`delaysusp.simulation.integrate` (module docstring).
    """
    T = _Template(op)
    n, K, m, p, J = T.n, T.K, T.m, T.p, T.J
    L, emit, evaluate, used, e = T.L, T.emit, T.evaluate, T.used, T.e

    def lookup(depth, s: str, icur: str, d: str):
        """``d<k> = x(s - tau) ...`` of the used delayed components, advancing ``js<delay>``."""

        def body(depth, dly, ks, past):
            if past:
                for k, c in ks:
                    emit(depth, f"{d}{k} = phi{c}")
                return
            emit(depth, "h00, h10, h01, h11 = hermite_weights((sd - tj) / hj, hj)")
            emit(depth, f"b = j * {n}")
            for k, c in ks:
                emit(
                    depth,
                    f"{d}{k} = h00 * X[b + {c}] + h10 * Fs[b + {c}] + h01 * X[b + {n + c}]"
                    f" + h11 * Fe[b + {c}]",
                )

        T.locate(depth, s, icur, body)

    def copy(depth, dst, src, ks):
        for k in ks:
            emit(depth, f"{dst}{k} = {src}{k}")

    def no_delay(depth, d, x):
        """Without delay (one block, tau = 0) the delayed state is the stage state."""
        if K == 1 and used:
            emit(depth, "if not delay:")
            copy(depth + 1, d, x, used)

    rn, rp = range(n), range(p)
    emit(
        0, f"def {_FUNC}(vals, taus, t, ws, wm, we, phi, bound, X, Fs, Fe, Y, store, sumsq, peak):"
    )
    emit(1, "N = len(t) - 1")
    for q in range(e):
        emit(1, f"v{q} = vals[{q}]")
    for j in range(J):
        emit(1, f"c0_{j} = vals[{e + j}]")
        emit(1, f"c1_{j} = vals[{e + J + j}]")
    for d in range(K):
        emit(1, f"tau{d} = taus[{d}]")
        emit(1, f"js{d} = 0")
        emit(1, f"j0_{d} = 0")
    emit(1, "tau_min = " + ("tau0" if K == 1 else f"min({', '.join(f'tau{d}' for d in range(K))})"))
    emit(1, "delay = tau_min > 0.0")
    emit(1, "t_first = t[0]")
    for k in rn:
        emit(1, f"phi{k} = phi[{k}]")
        emit(1, f"x{k} = phi{k}")
        emit(1, f"X[{k}] = x{k}")
        emit(1, f"fe{k} = 0.0")
    for r in rp:
        emit(1, f"q{r} = 0.0")
        emit(1, f"pk{r} = 0.0")
        emit(1, f"ye{r} = 0.0")
    for k in used:
        emit(1, f"da{k} = 0.0")
        emit(1, f"dm{k} = 0.0")
        emit(1, f"de{k} = 0.0")
    emit(1, "for i in range(N):")
    emit(2, "t0 = t[i]")
    emit(2, "t1 = t[i + 1]")
    emit(2, "h = t1 - t0")
    emit(2, "th = t0 + 0.5 * h")
    emit(2, "overlap = delay and h > tau_min")
    for c in range(m):
        emit(2, f"ws{c} = ws[i * {m} + {c}]")
        emit(2, f"wm{c} = wm[i * {m} + {c}]")
        emit(2, f"we{c} = we[i * {m} + {c}]")
    emit(2, "same = i > 0 and not overlap")
    for c in range(m):  # first same as last: x, x(t - tau) and w are those of the last step's end
        emit(2, f"same = same and ws{c} == we[(i - 1) * {m} + {c}]")
    emit(2, "if same:")
    copy(3, "k1_", "fe", rn)
    copy(3, "ys", "ye", rp)
    emit(3, "pass")
    emit(2, "else:")
    emit(3, "icur = i - 1 if i > 0 else 0")
    if used:
        emit(3, "if delay:")
        lookup(4, "t0", "icur", "da")
        no_delay(3, "da", "x")
    evaluate(3, "x", "da", "ws", kout="k1_", yout="ys")
    for k in rn:
        emit(2, f"Fs[i * {n} + {k}] = k1_{k}")
    emit(2, "iters = 1")
    emit(2, "if overlap:  # a delay shorter than the step: its own interpolant, 3 corrections")
    emit(3, "iters = 4")
    for k in rn:
        emit(3, f"X[(i + 1) * {n} + {k}] = x{k} + h * k1_{k}")
        emit(3, f"Fe[i * {n} + {k}] = k1_{k}")
    for d in range(K):
        emit(2, f"j0_{d} = js{d}")
    emit(2, "for it in range(iters):")
    for d in range(K):
        emit(3, f"js{d} = j0_{d}")
    prev, slot = "k1_", None
    for s, (a, when, tag) in enumerate(STAGES, start=2):  # k2, k3, k4: x + a h k_prev
        for k in rn:
            emit(3, f"s{s}_{k} = x{k} + {a}h * {prev}{k}")
        if used and tag != slot:
            emit(3, "if delay:")
            lookup(4, when, "i", f"d{tag}")
        no_delay(3, f"d{tag}", f"s{s}_")
        evaluate(3, f"s{s}_", f"d{tag}", f"w{tag}", kout=f"k{s}_")
        prev, slot = f"k{s}_", tag
    for k in rn:
        emit(3, f"xe{k} = x{k} + h / 6.0 * (k1_{k} + 2.0 * k2_{k} + 2.0 * k3_{k} + k4_{k})")
        emit(3, f"X[(i + 1) * {n} + {k}] = xe{k}")
    if used:
        emit(3, "if overlap:")
        for d in range(K):
            emit(4, f"js{d} = j0_{d}")
        lookup(4, "t1", "i", "de")
        emit(4, "pass")
        no_delay(3, "de", "xe")
    evaluate(3, "xe", "de", "we", kout="fe")
    for k in rn:
        emit(3, f"Fe[i * {n} + {k}] = fe{k}")
    emit(2, "if not (" + " and ".join(f"abs(xe{k}) <= bound" for k in rn) + "):")
    for r in rp:
        emit(3, f"sumsq[{r}] = q{r}")
        emit(3, f"peak[{r}] = pk{r}")
    emit(3, "return i, True")
    for k in rn:  # the Hermite midpoint of the finished step
        emit(2, f"xm{k} = 0.5 * (x{k} + xe{k}) + 0.125 * h * (k1_{k} - fe{k})")
    if used:
        emit(2, "if overlap:  # the outputs from the converged interpolant of the step")
        for d in range(K):
            emit(3, f"js{d} = j0_{d}")
        lookup(3, "th", "i", "dm")
        lookup(3, "t1", "i", "de")
        emit(3, "pass")
        no_delay(2, "dm", "xm")
    evaluate(2, "xm", "dm", "wm", yout="ym")
    no_delay(2, "de", "xe")
    evaluate(2, "xe", "de", "we", yout="ye")
    for r in rp:  # Simpson on the step with the Hermite midpoint
        emit(2, f"q{r} += h / 6.0 * (ys{r} * ys{r} + 4.0 * ym{r} * ym{r} + ye{r} * ye{r})")
        emit(2, f"pk{r} = max(pk{r}, abs(ys{r}), abs(ym{r}), abs(ye{r}))")
    if p:
        emit(2, "if store:")
        for r in rp:
            emit(3, f"Y[i * {p} + {r}] = ys{r}")
            emit(3, f"Y[(i + 1) * {p} + {r}] = ye{r}")
    copy(2, "x", "xe", rn)
    for r in rp:
        emit(1, f"sumsq[{r}] = q{r}")
        emit(1, f"peak[{r}] = pk{r}")
    emit(1, "return N, False")
    return "\n".join(L) + "\n"


def batch_source(op: Operator, delay: bool) -> str:
    """Python source of the batched kernel ``rk4b``: ``R`` runs on one grid, run index innermost.

    ``rk4b(vals, taus, t, ws, wm, we, past, zf, bound, X, Fs, Fe, Y, sumsq, peak, steps)``:
    ``vals`` (n_values, R) the operator values of each run in the order of
    :func:`values`; ``ws, wm, we`` (N, m) the inputs shared by the runs;
    ``past`` (2, n, R) the constant past twice, ``zf`` (1, n, R) zeros (the
    past as an interval of the interpolant: weights 1, 0, 0, 0, so no branch
    per run); ``X`` (MX, n, R), ``Fs, Fe`` (MF, n, R) the nodes, whole or a
    ring (node ``i`` in row ``i % MX``); ``Y`` (N+1, p, R), or (1, p, R) for
    the last outputs only; ``sumsq, peak`` (p, R); ``steps`` (R) int, ``N``
    for a run that did not diverge, else the step at whose end it left the
    bound. ``delay``: whether the delays are positive (``False``: one delay
    ``0``, ``x(t - 0) = x(t)``), fixed per source so that no branch sits
    inside a loop over the runs.

    The step is that of :func:`source`, split in loops over the runs that
    LLVM vectorises: the bookkeeping of a step (first same as last, the
    interval search and Hermite weights of each delayed lookup, the
    iterations of a step longer than a delay) runs once per step for all
    runs; each loop over the runs is straight-line code on scalars, its
    per-run state passed between loops through ``X``, ``Fs``, ``Fe`` and
    ``Y``. A run that leaves the bound stops counting and goes on from zero
    (finite, unused); the kernel returns once every run has stopped.
    """
    T = _Template(op)
    n, K, m, p = T.n, T.K, T.m, T.p
    emit, evaluate, used = T.emit, T.evaluate, T.used
    rn, rp = range(n), range(p)
    fresh = [T.e + j for j in range(2 * T.J)]  # the bounds' rows in vals

    def run_loop(depth, body_lines):
        """``for q in range(R):`` around ``body_lines``, the values they name loaded first."""
        names = sorted({int(x) for line in body_lines for x in re.findall(r"\bv(\d+)\b", line)})
        bounds = sorted(
            {
                (int(a), int(j))
                for line in body_lines
                for a, j in re.findall(r"\bc([01])_(\d+)\b", line)
            }
        )
        emit(depth, "for q in range(R):")
        for e in names:
            emit(depth + 1, f"v{e} = vals[{e}, q]")
        for a, j in bounds:
            emit(depth + 1, f"c{a}_{j} = vals[{fresh[a * T.J + j]}, q]")
        T.L.extend("    " * (depth + 1) + line for line in body_lines)

    def collect(fn):
        """Lines ``fn`` emits at depth 0 (to wrap in a run loop)."""
        keep, T.L[:] = list(T.L), []
        fn()
        body = list(T.L)
        T.L[:] = keep
        return body

    def locate(depth, s, icur, tag):
        """Scalar part of a lookup: interval and Hermite weights of each delay (per step)."""

        def body(depth, dly, ks, past):
            g = f"{tag}{dly}"
            if past:
                emit(depth, f"XA{g}, SA{g}, EA{g} = past, zf, zf")
                emit(depth, f"ja{g}, jb{g}, jf{g} = 0, 1, 0")
                emit(depth, f"w0{g}, w1{g}, w2{g}, w3{g} = 1.0, 0.0, 0.0, 0.0")
                return
            emit(depth, f"w0{g}, w1{g}, w2{g}, w3{g} = hermite_weights((sd - tj) / hj, hj)")
            emit(depth, f"ja{g}, jb{g}, jf{g} = j % MX, (j + 1) % MX, j % MF")
            emit(depth, f"XA{g}, SA{g}, EA{g} = X, Fs, Fe")

        T.locate(depth, s, icur, body)

    def interp(tag, d, x):
        """Per run: the delayed state ``d<k>`` from the weights of ``locate`` (or ``x`` at tau = 0)."""
        if not delay:
            for k in used:
                emit(0, f"{d}{k} = {x}{k}")
            return
        for dly, ks in T.delays_read():
            g = f"{tag}{dly}"
            for k, c in ks:
                emit(
                    0,
                    f"{d}{k} = w0{g} * XA{g}[ja{g}, {c}, q] + w1{g} * SA{g}[jf{g}, {c}, q]"
                    f" + w2{g} * XA{g}[jb{g}, {c}, q] + w3{g} * EA{g}[jf{g}, {c}, q]",
                )

    def load(names_rows):
        for name, arr, row, count in names_rows:
            for k in range(count):
                emit(0, f"{name}{k} = {arr}[{row}, {k}, q]")

    emit(
        0,
        f"def {_BATCH_FUNC}(vals, taus, t, ws, wm, we, past, zf, bound, X, Fs, Fe, Y, sumsq, peak, steps):",
    )
    emit(1, "N = len(t) - 1")
    emit(1, "R = X.shape[2]")
    emit(1, "MX = X.shape[0]")
    emit(1, "MF = Fs.shape[0]")
    emit(1, "ystep = 1 if Y.shape[0] > 1 else 0")
    for d in range(K):
        emit(1, f"tau{d} = taus[{d}]")
        emit(1, f"js{d} = 0")
        emit(1, f"j0_{d} = 0")
    emit(1, "tau_min = " + ("tau0" if K == 1 else f"min({', '.join(f'tau{d}' for d in range(K))})"))
    emit(1, "t_first = t[0]")
    emit(1, f"YS = np.zeros(({p}, R))")
    emit(1, "for q in range(R):")
    emit(2, "steps[q] = N")
    for k in rn:
        emit(2, f"X[0, {k}, q] = past[0, {k}, q]")
    for r in rp:
        emit(2, f"sumsq[{r}, q] = 0.0")
        emit(2, f"peak[{r}, q] = 0.0")
    emit(1, "for i in range(N):")
    emit(2, "t0 = t[i]")
    emit(2, "t1 = t[i + 1]")
    emit(2, "h = t1 - t0")
    emit(2, "th = t0 + 0.5 * h")
    emit(2, "overlap = h > tau_min" if delay else "overlap = False")
    emit(2, "xi, xn, fi, fp = i % MX, (i + 1) % MX, i % MF, (i + MF - 1) % MF")
    emit(2, "yi, yn = i * ystep, (i + 1) * ystep")
    for c in range(m):
        emit(2, f"ws{c} = ws[i, {c}]")
        emit(2, f"wm{c} = wm[i, {c}]")
        emit(2, f"we{c} = we[i, {c}]")
    emit(2, "same = i > 0 and not overlap")
    for c in range(m):  # first same as last: x, x(t - tau) and w are those of the last step's end
        emit(2, f"same = same and ws{c} == we[i - 1, {c}]")
    emit(2, "if same:  # k1 and ys: the last end derivative and outputs (Y[yi])")
    emit(3, "for q in range(R):")
    for k in rn:
        emit(4, f"Fs[fi, {k}, q] = Fe[fp, {k}, q]")
    for r in rp:
        emit(4, f"YS[{r}, q] = Y[yi, {r}, q]")
    emit(2, "else:")
    if delay and used:
        emit(3, "icur = i - 1 if i > 0 else 0")
        locate(3, "t0", "icur", "a")

    def stage1():
        load([("x", "X", "xi", n)])
        interp("a", "da", "x")
        evaluate(0, "x", "da", "ws", kout="k1_", yout="ys")
        for k in rn:
            emit(0, f"Fs[fi, {k}, q] = k1_{k}")
        for r in rp:
            emit(0, f"Y[yi, {r}, q] = ys{r}")
            emit(0, f"YS[{r}, q] = ys{r}")

    run_loop(3, collect(stage1))
    emit(2, "iters = 1")
    if delay:
        emit(2, "if overlap:  # a delay shorter than the step: its own interpolant, 3 corrections")
        emit(3, "iters = 4")
        emit(3, "for q in range(R):")
        for k in rn:
            emit(4, f"X[xn, {k}, q] = X[xi, {k}, q] + h * Fs[fi, {k}, q]")
            emit(4, f"Fe[fi, {k}, q] = Fs[fi, {k}, q]")
    for d in range(K):
        emit(2, f"j0_{d} = js{d}")
    if delay and used:
        locate(2, "th", "i", "m")
        locate(2, "t1", "i", "e")
    emit(2, "for it in range(iters):")

    def stages():
        load([("x", "X", "xi", n), ("k1_", "Fs", "fi", n)])
        prev, slot = "k1_", None
        for s, (a, _, tag) in enumerate(STAGES, start=2):
            for k in rn:
                emit(0, f"s{s}_{k} = x{k} + {a}h * {prev}{k}")
            if tag != slot or not delay:
                interp(tag, f"d{tag}", f"s{s}_")
            evaluate(0, f"s{s}_", f"d{tag}", f"w{tag}", kout=f"k{s}_")
            prev, slot = f"k{s}_", tag
        for k in rn:
            emit(
                0,
                f"X[xn, {k}, q] = x{k} + h / 6.0 * (k1_{k} + 2.0 * k2_{k} + 2.0 * k3_{k} + k4_{k})",
            )

    def end_derivative():  # its own loop: with a delay shorter than the step it reads X[xn]
        load([("xe", "X", "xn", n)])
        interp("e", "de", "xe")
        evaluate(0, "xe", "de", "we", kout="fe")
        for k in rn:
            emit(0, f"Fe[fi, {k}, q] = fe{k}")

    run_loop(3, collect(stages))
    run_loop(3, collect(end_derivative))

    def finish():
        load([("x", "X", "xi", n), ("xe", "X", "xn", n), ("k1_", "Fs", "fi", n)])
        load([("fe", "Fe", "fi", n)])
        for r in rp:  # ys from its own array: Y[yi] is Y[yn] when only the last row is kept
            emit(0, f"ys{r} = YS[{r}, q]")
        emit(0, "ok = " + " & ".join(f"(abs(xe{k}) <= bound)" for k in rn))
        emit(0, "st = steps[q]")
        emit(0, "alive = st == N")
        emit(0, "steps[q] = st if ok or not alive else i")
        emit(0, "live = alive & ok")
        emit(0, "nlive += 1 if live else 0")
        for k in rn:  # the Hermite midpoint of the finished step
            emit(0, f"xm{k} = 0.5 * (x{k} + xe{k}) + 0.125 * h * (k1_{k} - fe{k})")
        interp("m", "dm", "xm")
        interp("e", "de", "xe")
        evaluate(0, "xm", "dm", "wm", yout="ym")
        evaluate(0, "xe", "de", "we", yout="ye")
        for r in rp:  # Simpson on the step with the Hermite midpoint
            emit(0, f"a = sumsq[{r}, q]")
            emit(0, f"b = a + h / 6.0 * (ys{r} * ys{r} + 4.0 * ym{r} * ym{r} + ye{r} * ye{r})")
            emit(0, f"sumsq[{r}, q] = b if live else a")
            emit(0, f"a = peak[{r}, q]")
            emit(0, f"b = max(a, abs(ys{r}), abs(ym{r}), abs(ye{r}))")
            emit(0, f"peak[{r}, q] = b if live else a")
            emit(0, f"Y[yn, {r}, q] = ye{r} if ok else 0.0")
        for k in rn:  # a run that left the bound goes on from zero (finite, not counted)
            emit(0, f"X[xn, {k}, q] = xe{k} if ok else 0.0")
            emit(0, f"Fe[fi, {k}, q] = fe{k} if ok else 0.0")

    emit(2, "nlive = 0")
    run_loop(2, collect(finish))
    emit(2, "if nlive == 0:")
    emit(3, "return 0")
    emit(1, "return 0")
    return "\n".join(T.L) + "\n"


def python_kernel(op: Operator):
    """The generated kernel as a plain Python function (call it on flat lists)."""
    key = _key(op)
    if key not in _python:
        scope = {"law_force": _laws.law_force, "hermite_weights": _scheme.hermite_weights}
        exec(compile(source(op), f"<delaysusp kernel {key}>", "exec"), scope)  # noqa: S102 - generated above
        _python[key] = scope[_FUNC]
    return _python[key]


def kernel_dir() -> Path:
    """Where the generated kernel files live (numba caches each beside it, or in ``NUMBA_CACHE_DIR``).

    ``DELAYSUSP_KERNEL_DIR``, else ``$XDG_CACHE_HOME/delaysusp/kernels`` (``~/.cache`` by default).
    """
    env = os.environ.get("DELAYSUSP_KERNEL_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "delaysusp" / "kernels"


_HEADER = '''"""Generated by delaysusp.simulation._codegen for one operator pattern; do not edit."""
from numba import njit

from delaysusp.simulation import _laws, _scheme

law_force = njit(cache=True, nogil=True)(_laws.law_force)
hermite_weights = njit(cache=True, nogil=True)(_scheme.hermite_weights)


@njit(cache=True, nogil=True)
'''
# The batched kernel's loops over the runs read history rows and write the new node of X, Fs,
# Fe: LLVM vectorises them behind run-time checks that those rows do not overlap, more checks
# than its default limit (128) allows. The option is LLVM's, process-wide, and only lets more
# loops vectorise (measured on the quarter car: 55 instead of 93 ns per run and step).
_BATCH_HEADER = _HEADER.replace(
    "from numba import njit\n",
    "import llvmlite.binding\nimport numpy as np\nfrom numba import njit\n\n"
    'llvmlite.binding.set_option("delaysusp", "-vectorize-memory-check-threshold=4096")\n',
)


def _module_path(op: Operator, batch: bool | None = None) -> tuple[str, Path]:
    """Module name and file of the one-run kernel, or of the batched one (``batch``: with delay)."""
    if batch is None:
        name = f"k_{_key(op)}"
    else:
        name = f"b{int(batch)}_{_key(op)}"
    return name, kernel_dir() / f"{name}.py"


def is_cached(op: Operator, batch: bool | None = None) -> bool:
    """Whether numba's on-disk cache holds this pattern's compiled kernel (without importing numba).

    ``batch``: the batched kernel (``True`` with positive delays, ``False`` for
    ``tau = 0``) instead of the one-run kernel. Looks where numba's cache
    locators put it (``NUMBA_CACHE_DIR/<folder>_<hash>/`` when that is set,
    else ``__pycache__`` beside the generated file); a cache elsewhere counts
    as absent, which only makes a long first run take the uncompiled path.
    """
    name, path = _module_path(op, batch)
    if not path.exists():
        return False
    func = _FUNC if batch is None else _BATCH_FUNC
    env = os.environ.get("NUMBA_CACHE_DIR")
    dirs = list(Path(env).glob(f"{path.parent.name}_*")) if env else [path.parent / "__pycache__"]
    return any(True for d in dirs for _ in d.glob(f"{name}.{func}-*.nbi"))


def loaded(op: Operator, batch: bool | None = None):
    """The kernel if this process has loaded it already, else ``None``."""
    return _compiled.get(_module_path(op, batch)[0])


def write_module(op: Operator, batch: bool | None = None) -> tuple[str, Path]:
    """Write the kernel's module file (when absent or different); its module name and path."""
    name, path = _module_path(op, batch)
    text = _HEADER + source(op) if batch is None else _BATCH_HEADER + batch_source(op, batch)
    if not path.exists() or path.read_text() != text:
        from .._util.fileio import atomic_write_text

        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write_text(path, text)
        except OSError:  # no writable cache folder: a private temporary one (compiles per process)
            import tempfile

            path = Path(tempfile.mkdtemp(prefix="delaysusp-kernels-")) / path.name
            atomic_write_text(path, text)
    return name, path


def compiled_kernel(op: Operator, batch: bool | None = None):
    """The generated kernel compiled by numba (loaded from its cache when there; call it on arrays).

    ``batch``: the batched kernel of :func:`batch_source` (``True``: positive
    delays) instead of the one-run kernel of :func:`source`.
    """
    name = _module_path(op, batch)[0]
    if name in _compiled:
        return _compiled[name]
    with _lock:  # threads of a batch: one loads (or compiles), the others wait for it
        if name in _compiled:
            return _compiled[name]
        name, path = write_module(op, batch)
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
        _compiled[name] = getattr(module, _FUNC if batch is None else _BATCH_FUNC)
    return _compiled[name]
