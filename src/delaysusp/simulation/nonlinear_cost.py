"""What a run of :func:`~delaysusp.simulation.nonlinear.simulate_nonlinear` costs: path and memory.

Two estimates made before a nonlinear run starts, so that the integrator
(:mod:`delaysusp.simulation.nonlinear`) neither waits for a compile the
Python path would beat nor allocates more than it may:

* :func:`choose_compiled`: the numba kernel of
  :mod:`delaysusp.simulation._damper_kernel` is worth loading when the
  Python-float path would cost more (:data:`POINT_COST` per step and state)
  than loading it from numba's cache (0.3 s) or, before it is cached,
  compiling it (3 s): the budgets of the linear integrator
  (:data:`~delaysusp.simulation.integrate.PYTHON_BUDGET`,
  :data:`~delaysusp.simulation.integrate.COMPILE_BUDGET`).
* :func:`run_bytes`: the memory a run of a path holds, compared by the
  integrator with :data:`~delaysusp.simulation.integrate.MAX_RUN_BYTES`.
"""

from __future__ import annotations

__all__ = ["POINT_COST", "choose_compiled", "kernel_cached", "run_bytes"]

#: Estimated cost of the Python-float path per step and state [s]: measured 13 us (0.38 s for
#: the 4-state car's 7187 steps) on the shared 2-core machine, 35 us at a load of 6.
POINT_COST = 1.2e-5


def run_bytes(path: str, steps: int, n: int, p: int) -> int:
    """Bytes a run of ``steps`` RK4 steps of an ``n``-state, ``p``-output system holds.

    The compiled kernel fills preallocated float64 arrays (``X``, ``Fs``, ``Fe``:
    ``3 n``; ``Y`` and the outputs: ``2 p``; the grid and its weights, with
    copies: 8 per step); the Python paths' lists of floats cost about 3 times
    arrays of ``6 n + 3 p + 4`` per step.
    """
    if path == "compiled":
        return 8 * (steps + 1) * (3 * n + 2 * p + 8)
    return 8 * (steps + 1) * (6 * n + 3 * p + 4) * 3


def kernel_cached() -> bool:
    """Whether numba's cache holds the compiled damper kernel, newer than its source."""
    import os
    from pathlib import Path as _P

    src = _P(__file__).with_name("_damper_kernel.py")
    env = os.environ.get("NUMBA_CACHE_DIR")
    dirs = list(_P(env).glob(f"{src.parent.name}_*")) if env else [src.parent / "__pycache__"]
    stamp = src.stat().st_mtime
    return any(
        f.stat().st_mtime >= stamp for d in dirs for f in d.glob("_damper_kernel.rk4_damper-*.nbi")
    )


def choose_compiled(work: int) -> bool:
    """Compiled when the Python-float path would cost more than loading (or compiling) the kernel.

    ``work``: steps times states. The budgets of
    :func:`delaysusp.simulation.integrate._choose_path`: 0.3 s (import and
    load) with the kernel in numba's cache, 3 s (a compile) without; once
    loaded in this process, always.
    """
    import sys

    from .integrate import COMPILE_BUDGET, PYTHON_BUDGET

    if "delaysusp.simulation._damper_kernel" in sys.modules:
        return True
    budget = PYTHON_BUDGET if kernel_cached() else COMPILE_BUDGET
    return work * POINT_COST > budget
