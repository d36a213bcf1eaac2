"""Benchmark: one update of ``delaysusp explore``, the work behind each slider move or click.

Run from the repository root::

    PYTHONPATH=src python benchmarks/bench_explore.py [--moves 40] [--models quarter-car,full-car]

For each model the point walks like a dragged slider: ``--moves`` steps of the
delay ``tau`` (1 ms each, across the critical delay), then of the adjustable
damping, then clicks on random cells of the chart. Each step is timed as the
page's server does it:

* ``evaluate``: :meth:`ExploreState.evaluate` alone (exact stability, roots,
  simulation with ISO 2631-1 comfort, frequency response), split by part; the
  page shows the exact verdict, windows and frequency response first
  (``ExploreState.FIRST_PARTS``) and the simulation and roots in a second step
  (the spectral roots after a jump to a long delay and the ISO 8608 road's
  sampling are the slow parts), so the "first step" line is what the user
  waits for before the verdict changes;
* ``refresh``: the whole server-side update of :class:`ExploreView` (the
  state's work and the Bokeh models filled for the browser), without the chart
  (a move along the chart's axes keeps it);
* ``chart``: the chart recomputed after a parameter off its axes changed.

The target is 150 ms per update (issue 16). The first update of a process
loads the compiled kernels from numba's cache and is reported apart. Timings
on a shared machine are inflated by other load; the load average is printed.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

TARGET_MS = 150.0


def _stats(values_s: list[float]) -> str:
    ms = sorted(v * 1e3 for v in values_s)
    p90 = ms[min(len(ms) - 1, int(0.9 * len(ms)))]
    return f"median {statistics.median(ms):6.1f}  p90 {p90:6.1f}  max {ms[-1]:6.1f} ms"


def _path(state, moves: int, seed: int = 0):
    """The walk: tau up across the critical delay, c_r (or the first damping) up, clicks."""
    damping = state.x if state.x != "tau" else next(iter(state.parameters))
    rng = np.random.default_rng(seed)
    for k in range(moves):
        yield "tau", lambda k=k: state.set_value("tau", min(0.015 + 0.001 * k, state.tau_max))
    base = state.values[damping]
    for k in range(moves):
        yield damping, lambda k=k: state.set_value(damping, base + 10.0 * k)
    f = state.fields[state.x]
    for _ in range(moves):
        x = rng.uniform(f.start, f.end)
        y = rng.uniform(0.0, state.tau_max)
        yield "click", lambda x=x, y=y: state.move_to(x, y)


def bench_model(model: str, moves: int, with_view: bool) -> None:
    from delaysusp.explore.state import ExploreState

    state = ExploreState(model)
    t0 = time.perf_counter()
    state.evaluate()
    print(f"\n{model}: first update (kernels from numba's cache) {time.perf_counter() - t0:.2f} s")
    rows: dict[str, list[float]] = {}
    parts: dict[str, list[float]] = {}
    first_step: list[float] = []
    over = first_over = 0
    for kind, move in _path(state, moves):
        move()
        t = time.perf_counter()
        r = state.evaluate()
        dt = time.perf_counter() - t
        rows.setdefault(kind, []).append(dt)
        over += dt * 1e3 > TARGET_MS
        first_step.append(sum(r.seconds[k] for k in state.FIRST_PARTS))
        first_over += first_step[-1] * 1e3 > TARGET_MS
        for name, s in r.seconds.items():
            if name != "total":
                parts.setdefault(name, []).append(s)
    every = [v for vs in rows.values() for v in vs]
    for kind, vs in rows.items():
        print(f"  evaluate, {kind:<26} {_stats(vs)}")
    print(f"  evaluate, all {len(every):<3} updates           {_stats(every)}")
    print(f"  updates over {TARGET_MS:g} ms: {over} of {len(every)}")
    print(f"  first step on the page (verdict, response) {_stats(first_step)}")
    print(f"  first steps over {TARGET_MS:g} ms: {first_over} of {len(first_step)}")
    for name, vs in parts.items():
        print(f"    part {name:<12} {_stats(vs)}")
    if with_view:
        from delaysusp.explore.app import ExploreView

        view = ExploreView(ExploreState(model))
        times = []
        for _, move in _path(view.state, moves, seed=1):
            move()
            t = time.perf_counter()
            view.refresh(chart=False)
            times.append(time.perf_counter() - t)
        print(f"  refresh (state + Bokeh models)     {_stats(times)}")
        charts = []
        for k in range(5):
            name = "base_damping" if "base_damping" in view.state.parameters else None
            name = name or next(n for n in view.state.parameters if n not in (view.state.x,))
            view.state.set_value(name, view.state.values[name] * (1.0 + 0.01 * (k + 1)))
            t = time.perf_counter()
            view.refresh(chart=True)
            charts.append(time.perf_counter() - t)
        print(f"  refresh with a new chart           {_stats(charts)}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--moves", type=int, default=40, help="steps of each kind (default 40)")
    p.add_argument(
        "--models",
        default="quarter-car,half-car,full-car",
        help="comma-separated presets (default quarter-car,half-car,full-car)",
    )
    p.add_argument("--no-view", action="store_true", help="skip the Bokeh part")
    args = p.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    for model in args.models.split(","):
        bench_model(model.strip(), args.moves, not args.no_view)


if __name__ == "__main__":
    main()
