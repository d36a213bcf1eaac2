"""Compiled (numba) RK4 delay integrator for one run: the generated straight-line kernel.

The batched kernel (:mod:`delaysusp.simulation._kernel`) keeps the run index
innermost so that a batch vectorises; for one run that layout costs a loop of
length 1 around every stage and a pass through memory between them. One run
instead takes the kernel generated from the same template for its operator's
sparsity pattern (:mod:`delaysusp.simulation._codegen`):
every stage written out on local scalars, the operator's values read into
locals once, compiled by numba and kept in numba's on-disk cache, so a pattern
compiles once. The uncompiled path (:mod:`delaysusp.simulation._pypath`) runs
the same source without numba.
"""

from __future__ import annotations

import numpy as np

from . import _codegen
from ._operator import Operator

__all__ = ["integrate_compiled"]


def integrate_compiled(op: Operator, taus, grid, phi, bound: float, store: bool):
    """One run on the node grid; returns ``(X, Y, sumsq, peak, steps, diverged)`` as arrays.

    As :func:`delaysusp.simulation._pypath.integrate_python`, compiled.
    """
    t, _, _, ws, wm, we = grid
    n, p, N = op.n, op.p, t.size - 1
    X, Fs, Fe = np.empty((N + 1) * n), np.empty(N * n), np.empty(N * n)
    Y = np.zeros((N + 1) * p if store else p)
    sumsq, peak = np.zeros(p), np.zeros(p)
    steps, diverged = _codegen.compiled_kernel(op)(
        _codegen.values(op), np.ascontiguousarray(taus, dtype=float), t,
        np.ascontiguousarray(ws).ravel(), np.ascontiguousarray(wm).ravel(),
        np.ascontiguousarray(we).ravel(), np.ascontiguousarray(phi, dtype=float), float(bound),
        X, Fs, Fe, Y, bool(store), sumsq, peak,
    )  # fmt: skip
    y = Y.reshape(N + 1, p) if store else np.zeros((1, p))
    return X.reshape(N + 1, n), y, sumsq, peak, int(steps), bool(diverged)
