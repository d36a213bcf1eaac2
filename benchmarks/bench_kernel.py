"""Benchmark of the RK4 delay kernels (issue 14): one run, a batch, the first run, the flop rate.

Case: the paper's quarter car, c_r = 1300 N*s/m, tau = 0.025 s, the default
speed bump, 5 s at the default step. Printed:

* ns per step of one run: the generated one-run kernel
  (:mod:`delaysusp.simulation._codegen`) beside the old ``rk4_single`` of commit ``BASE`` (its
  source taken by ``git show``), alternating, medians of ``--rounds`` rounds,
  thread CPU time (the 2 cores are shared); and the uncompiled path's cost;
* per-run time of a ``--batch`` run batch (``simulate_batch``, all cores),
  the batched kernel alone (one call of 512 runs, thread CPU time), the same
  batch in a fresh process with empty caches (the compile included) and warm, and the batched
  kernel's floating-point rate against this machine's peaks
  (AMD EPYC 2.0 GHz, AVX2 + FMA: about 4 GFLOP/s scalar, 32 GFLOP/s SIMD per
  core), the flops per step counted from the operator's nonzeros;
* a fresh process running ``simulate`` with numba's cache empty
  (``NUMBA_CACHE_DIR`` a new temporary folder) and warm, alternating;
* the whole-process ``delaysusp simulate --json`` beside JiTCDDE's whole
  process (fresh compile, and the module reused), from ``bench_simulate``'s workers.

Usage: ``PYTHONPATH=src python benchmarks/bench_kernel.py [--rounds 7] [--batch 10000] [--skip-jitcdde]``
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
import bench_simulate  # noqa: E402 - its JiTCDDE workers and case constants

CR, TAU, T = bench_simulate.CR, bench_simulate.TAU, bench_simulate.T
PEAK_SCALAR, PEAK_SIMD = 4.0e9, 32.0e9  # [FLOP/s per core]
#: The commit whose one-run kernel is the old figure (array-indexed ``rk4_single``, one law).
BASE = "c15a087"


def _case():
    from delaysusp.model.quarter_car import PAPER_TABLE2, quarter_car_dde
    from delaysusp.model.roads import SpeedBump
    from delaysusp.simulation import _operator
    from delaysusp.simulation.integrate import _delay_blocks, prepare_grid, resolve_delays
    from delaysusp.simulation.simulate import step_for

    car, road = PAPER_TABLE2.with_adjustable_damping(CR), SpeedBump()
    dde = quarter_car_dde(car)
    dt = step_for(car, None, TAU, road.max_frequency, T)
    taus, B, Cd, A, C = _delay_blocks(dde, resolve_delays(dde, TAU))
    grid = prepare_grid(road.displacement, 1, T, dt, taus, road.breakpoints(T))
    op = _operator.build(A, B, dde.E, C, Cd, dde.D, None)
    return dde, (A, B, C, Cd), taus, grid, op


def _main_single(op):
    """The one-run kernel of commit :data:`BASE` (``rk4_single``, array-indexed), compiled from its source."""
    folder = Path(tempfile.gettempdir()) / "delaysusp_bench_main_kernel"
    folder.mkdir(exist_ok=True)
    for name in ("_kernel_single", "_laws", "_scheme"):
        src = subprocess.run(
            ["git", "show", f"{BASE}:src/delaysusp/simulation/{name}.py"],
            cwd=ROOT, capture_output=True, text=True, check=True,
        ).stdout  # fmt: skip
        src = src.replace(
            "from . import _laws, _scheme", "import main_laws as _laws, main_scheme as _scheme"
        )
        src = src.replace("from ..model.force_law import", "from delaysusp.model.force_law import")
        path = folder / f"main{name}.py"
        if not path.exists() or path.read_text() != src:
            path.write_text(src)
    sys.path.insert(0, str(folder))
    import main_kernel_single

    law = np.zeros(0)
    args = _operator_rows_main(op)
    return main_kernel_single.rk4_single, args, law


def _operator_rows_main(op):
    """The operator rows of :data:`BASE` (one law slot: z has one force entry)."""
    from delaysusp.simulation._operator import _csr

    state = np.hstack([op.state, np.zeros((op.n, 1))])
    output = np.hstack([op.output, np.zeros((op.p, 1))])
    out = []
    for M in (state, output, np.zeros((3, state.shape[1]))):
        out.extend(_csr(M))
    return (*out, 0, 0.0, 0.0)


def flops_per_step(op) -> int:
    """Floating-point operations of one RK4 step (first same as last, delay >= step).

    Four state evaluations (``k2, k3, k4`` and the end derivative) and two
    output evaluations at 2 flops per nonzero; two delayed lookups (the
    Hermite weights, 12 flops, and 7 per delayed state); the stage states
    (2 n each for three, 8 n for the new node, 6 n for the midpoint) and
    Simpson (8 per output).
    """
    n, nd, p = op.n, op.K * op.n, op.p
    rows = 4 * 2 * int(np.count_nonzero(op.state)) + 2 * 2 * int(np.count_nonzero(op.output))
    return rows + 2 * (12 + 7 * nd) + 3 * 2 * n + 8 * n + 6 * n + 8 * p


def single_run(rounds: int) -> None:
    from delaysusp.simulation import _codegen

    dde, (A, B, C, Cd), taus, grid, op = _case()
    t, _, _, ws, wm, we = grid
    N, n, p = t.size - 1, op.n, op.p
    phi = np.zeros(n)
    t0 = time.perf_counter()
    gen = _codegen.compiled_kernel(op)
    vals = _codegen.values(op)
    flat = [np.ascontiguousarray(w).ravel() for w in (ws, wm, we)]
    fbufs = [np.zeros((N + 1) * n), np.zeros(N * n), np.zeros(N * n), np.zeros(p)]

    def new():
        s2, pk = np.zeros(p), np.zeros(p)
        gen(vals, taus, t, *flat, phi, 1e3, *fbufs, False, s2, pk)
        return s2

    new()
    print(
        f"  first call of the generated kernel (compile or cache load): {time.perf_counter() - t0:.2f} s"
    )
    old_kernel, old_args, _ = _main_single(op)
    bufs = [np.zeros((N + 1, n)), np.zeros((N, n)), np.zeros((N, n)), np.zeros((1, p))]

    def old():
        s2, pk = np.zeros(p), np.zeros(p)
        old_kernel(*old_args, taus, t, ws, wm, we, phi, 1e3, *bufs, False, s2, pk)
        return s2

    t0 = time.perf_counter()
    old()
    print(
        f"  first call of the old rk4_single (compile or cache load): {time.perf_counter() - t0:.2f} s"
    )
    print(
        f"  integral y^2 generated vs old: max rel. difference {np.max(np.abs(new() / old() - 1)):.1e}"
    )
    res: dict[str, list[float]] = {"generated kernel (new)": [], "the old rk4_single": []}
    reps = 20
    for _ in range(rounds):
        for name, f in zip(res, (new, old), strict=True):
            c0 = time.thread_time()
            for _ in range(reps):
                f()
            res[name].append((time.thread_time() - c0) / reps / N * 1e9)
    for name, v in res.items():
        print(
            f"  {name}: median {statistics.median(v):.0f} ns/step (rounds {[round(x) for x in v]})"
        )
    print(f"  ({N} steps; goal <= 150 ns/step; scalar peak ~{flops_per_step(op) / 4:.0f} ns/step)")
    # the uncompiled path runs the same source on lists
    from delaysusp.simulation._pypath import integrate_python

    c0 = time.thread_time()
    integrate_python(op, taus, grid, phi, 1e3, False)
    per = (time.thread_time() - c0) / N
    nnz = sum(int(np.count_nonzero(M)) for M in (op.state, op.output, op.law_rows))
    print(
        f"  uncompiled path (same source, Python lists): {per * 1e6:.1f} us/step, "
        f"{per / nnz * 1e9:.0f} ns per step and operator nonzero ({nnz} nonzeros)"
    )


def batch(size: int) -> None:
    from delaysusp.model.quarter_car import PAPER_TABLE2, quarter_car_matrices
    from delaysusp.model.roads import SpeedBump
    from delaysusp.simulation import _operator
    from delaysusp.simulation.batch import simulate_batch
    from delaysusp.simulation.integrate import integrate_batch

    _, _, taus, grid, op = _case()
    cars = [PAPER_TABLE2.with_adjustable_damping(c) for c in np.linspace(500, 1500, size)]
    simulate_batch(cars[:256], TAU, SpeedBump(), T)  # compile / cache load, not timed
    w0, c0 = time.perf_counter(), time.process_time()
    res = simulate_batch(cars, TAU, SpeedBump(), T)
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    N = grid[0].size - 1
    flops = flops_per_step(op) * N * size
    cores = os.cpu_count() or 1
    print(
        f"  {size} runs of {T:g} s ({N} steps, dt {res.dt[0]:.3g} s) on {cores} cores: wall "
        f"{wall:.2f} s, CPU {cpu:.2f} s; per run {cpu / size * 1e3:.3f} ms CPU "
        f"({wall / size * 1e3:.3f} ms wall); goal <= 5 s wall, aim 2 s"
    )
    rate = flops / cpu
    print(
        f"  {flops_per_step(op)} flops/step: {rate / 1e9:.2f} GFLOP/s per core "
        f"= {rate / PEAK_SCALAR:.0%} of scalar peak, {rate / PEAK_SIMD:.0%} of SIMD peak"
    )
    # the kernel alone: one call of 512 runs (simulate_batch's chunk), thread CPU time
    R = 512
    mats = [quarter_car_matrices(c) for c in cars[:R]]
    args = _operator.stack_linear(*(np.stack([m[a] for m in mats]) for a in range(6)))
    phi = np.zeros((4, R))
    times = []
    for _ in range(5):
        c0 = time.thread_time()
        integrate_batch(None, taus, grid, phi, 1e3, states=False, stacked=(args, 3))
        times.append((time.thread_time() - c0) / (R * N))
    per = statistics.median(times)
    rate = flops_per_step(op) / per
    print(
        f"  batched kernel alone ({R} runs per call): {per * 1e9:.1f} ns per run and step, "
        f"{rate / 1e9:.2f} GFLOP/s = {rate / PEAK_SCALAR:.0%} of scalar peak, "
        f"{rate / PEAK_SIMD:.0%} of SIMD peak (one core)"
    )


_COLD_BATCH = (
    "import time; t0 = time.perf_counter(); import numpy as np;"
    "from delaysusp.model.quarter_car import PAPER_TABLE2;"
    "from delaysusp.model.roads import SpeedBump;"
    "from delaysusp.simulation import _kernel;"
    "from delaysusp.simulation.batch import simulate_batch;"
    "_kernel.PATH = {path!r};"
    "cars = [PAPER_TABLE2.with_adjustable_damping(c) for c in np.linspace(500, 1500, {size})];"
    "simulate_batch(cars, {tau}, SpeedBump(), {T}); print(time.perf_counter() - t0)"
)


def cold_batch(size: int) -> None:
    """A fresh process, numba's cache and the kernel folder empty: the first batch after install."""
    for path, label in ((None, "auto"),):
        code = _COLD_BATCH.format(path=path, size=size, tau=TAU, T=T)
        with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as kernels:
            env = dict(
                os.environ, PYTHONPATH=str(ROOT / "src"), NUMBA_CACHE_DIR=cache,
                DELAYSUSP_KERNEL_DIR=kernels,
            )  # fmt: skip
            cold = []
            for _ in range(2):
                t0 = time.perf_counter()
                subprocess.run([sys.executable, "-c", code], env=env, check=True)
                cold.append(time.perf_counter() - t0)
        print(
            f"  {size} runs in a fresh process, {label}: cold cache {cold[0]:.2f} s, "
            f"warm {cold[1]:.2f} s"
        )


_FIRST_RUN = (
    "import time; t0 = time.perf_counter();"
    "from delaysusp.model.quarter_car import PAPER_TABLE2;"
    "from delaysusp.model.roads import SpeedBump;"
    "from delaysusp.simulation.simulate import simulate;"
    "r = simulate(PAPER_TABLE2.with_adjustable_damping({cr}), {tau}, SpeedBump(), {T}, "
    "output_series=False, method='{method}');"
    "print(time.perf_counter() - t0)"
)


def _fresh(code: str, cache: str, *args: str) -> float:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"), NUMBA_CACHE_DIR=cache)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, *args, code], env=env, check=True, capture_output=True)
    return time.perf_counter() - t0


def first_run(rounds: int, durations=(5.0, 20.0)) -> None:
    for method in ("auto", "compiled"):
        for T_ in durations:
            code = _FIRST_RUN.format(cr=CR, tau=TAU, T=T_, method=method)
            cold, warm = [], []
            for _ in range(rounds):
                with tempfile.TemporaryDirectory() as cache:
                    cold.append(_fresh(code, cache, "-c"))
                    warm.append(_fresh(code, cache, "-c"))
            c, w = statistics.median(cold), statistics.median(warm)
            print(
                f"  simulate {T_:g} s, method={method!r}: cold cache {c:.2f} s, warm {w:.2f} s "
                f"(ratio {c / w:.2f}; goal <= 1.5)"
            )


def whole_process(skip_jitcdde: bool) -> None:
    with tempfile.TemporaryDirectory() as cache:
        cmd = ("-m", "delaysusp", "simulate", "--json", "--tau", str(TAU), "--cr", str(CR))
        env = dict(os.environ, PYTHONPATH=str(ROOT / "src"), NUMBA_CACHE_DIR=cache)
        times = {}
        for label in ("cold cache", "warm cache", "warm cache"):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, *cmd], env=env, check=True, capture_output=True)
            times[label] = time.perf_counter() - t0
    print("  " + ", ".join(f"delaysusp simulate --json {k}: {v:.2f} s" for k, v in times.items()))
    if skip_jitcdde:
        return
    try:
        _, fresh = bench_simulate._fresh("jitcdde")
        jc = bench_simulate.run_jitcdde(1e-8, 1e-12)
    except (subprocess.CalledProcessError, ImportError) as exc:  # pragma: no cover
        print(f"  JiTCDDE not available: {exc}")
        return
    print(
        f"  JiTCDDE whole process (C generation + compile + run): {fresh:.2f} s; module reused: "
        f"{jc['integration_s']:.3f} s per run"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--batch", type=int, default=10_000)
    ap.add_argument("--skip-jitcdde", action="store_true")
    args = ap.parse_args()
    print(f"cores: {os.cpu_count()}, load average {os.getloadavg()}")
    print("one run (thread CPU time):")
    single_run(args.rounds)
    print("batch:")
    batch(args.batch)
    cold_batch(args.batch)
    print("first run in a fresh process (medians):")
    first_run(max(1, args.rounds // 3))
    print("whole process:")
    whole_process(args.skip_jitcdde)


if __name__ == "__main__":
    main()
