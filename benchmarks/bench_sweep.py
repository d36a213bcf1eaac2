"""Benchmark: a 100 x 100 sweep of 5-s speed-bump simulations (target: < 30 s on 2 cores).

Grid: ``cr`` 500..1500 N*s/m x ``tau`` 0..0.1 s, the paper's Table 2 car, the
default speed bump (10 km/h), the constant law with the ideal delayed force
(the paper's model), every index of :data:`delaysusp.studies.sweep.INDEX_COLUMNS`
including the W_k weighted comfort, rows written to a CSV as they finish.

Printed: wall time and simulations per second of the full sweep on all
workers, and the scaling from 1 to 2 workers on a subset (same points).
The machine's 2 cores are shared with other jobs: timings may be inflated
and the scaling understated by their load (``os.getloadavg`` is printed).

Usage: ``PYTHONPATH=src python benchmarks/bench_sweep.py [--n 100] [--subset 2000]``
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from delaysusp.model.axes import parse_axis
from delaysusp.model.control_laws import ConstantDamping
from delaysusp.model.quarter_car import PAPER_TABLE2
from delaysusp.model.roads import SpeedBump
from delaysusp.studies.sweep import SweepSpec, run_chunk, run_sweep


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100, help="points per axis")
    ap.add_argument("--subset", type=int, default=2000, help="points of the scaling runs")
    args = ap.parse_args()
    spec = SweepSpec(
        parse_axis(f"cr:500:1500:{args.n}", control=True),
        parse_axis(f"tau:0:0.1:{args.n}", control=True),
        PAPER_TABLE2,
        ConstantDamping(),
        SpeedBump(),
        5.0,
    )
    run_chunk(spec, [0, spec.size - 1])  # JIT (cache) warm-up, not timed
    print(f"cores: {os.cpu_count()}, load average before: {os.getloadavg()}")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "sweep.csv"
        t0 = time.perf_counter()
        res = run_sweep(spec, out, workers=os.cpu_count())
        wall = time.perf_counter() - t0
        rows = sum(1 for _ in out.open()) - 1
        print(
            f"full sweep {args.n}x{args.n} = {spec.size} simulations of 5 s on {res.workers} "
            f"workers: {wall:.2f} s, {spec.size / wall:.0f} simulations/s, {rows} CSV rows, "
            f"{int(res.values['diverged'].sum())} diverged  [target < 30 s: "
            f"{'met' if wall < 30 else 'NOT met'}]"
        )
        # scaling on a subset spread over the grid (same points for both)
        sub = SweepSpec(
            parse_axis(f"cr:500:1500:{max(1, args.subset // 50)}", control=True),
            parse_axis("tau:0:0.1:50", control=True),
            PAPER_TABLE2,
            ConstantDamping(),
            SpeedBump(),
            5.0,
        )
        rates = {}
        for w in (1, 2):
            t0 = time.perf_counter()
            run_sweep(sub, workers=w)
            rates[w] = sub.size / (time.perf_counter() - t0)
            print(f"subset of {sub.size} on {w} worker(s): {rates[w]:.0f} simulations/s")
        print(f"scaling 1 -> 2 workers: {rates[2] / rates[1]:.2f}x (ideal 2.00x)")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
