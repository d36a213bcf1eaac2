"""Benchmark: whole-process ``delaysusp simulate --json`` beside JiTCDDE's whole process (issue 14).

The paper's quarter car (c_r = 1300 N*s/m, tau = 0.025 s) over the default speed
bump for 5 s, each job a fresh Python process timed from start to exit, run
alternately (one of each per round, so the load of a shared machine hits all of
them alike), median and max of ``--rounds`` rounds:

* ``delaysusp simulate --json --tau 0.025 --cr 1300 --duration 5``: the CLI as a user runs it
  (byte code cached, as for an installed package);
* JiTCDDE, fresh: symbolic set-up, C generation, compile, one integration
  (rtol 1e-8, atol 1e-12, as ``bench_simulate.py``);
* JiTCDDE, its compiled module reused: the module saved once (``save_compiled``),
  loaded by a new process (``module_location``) that sets up the symbols and
  integrates once.

Goals (issue 14): delaysusp at least 5x faster than JiTCDDE fresh, and faster
than JiTCDDE with its module reused. The body-acceleration RMS of each job is
printed beside its time, so that the jobs are seen to compute the same thing.

Usage: ``PYTHONPATH=src python benchmarks/bench_whole_process.py [--rounds 7]``
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

CLI = ["-m", "delaysusp", "simulate", "--json", "--tau", "0.025", "--cr", "1300", "--duration", "5"]


def _env() -> dict:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPATH"] = str(ROOT / "src")
    env["PYTHONPYCACHEPREFIX"] = str(Path(tempfile.gettempdir()) / "bench_whole_process_pyc")
    return env


def _worker(mode: str, module: str) -> None:
    """One JiTCDDE job in this process; prints the body-acceleration RMS as JSON."""
    import bench_simulate
    import numpy as np

    jitcdde, f, _ = bench_simulate._jitcdde_system()
    if mode == "save":
        dde = jitcdde(f, max_delay=bench_simulate.TAU, verbose=False)
        dde.compile_C(simplify=False, do_cse=False, verbose=False)
        dde.save_compiled(module, overwrite=True)
        return
    if mode == "fresh":
        dde = jitcdde(f, max_delay=bench_simulate.TAU, verbose=False)
        dde.compile_C(simplify=False, do_cse=False, verbose=False)
    else:
        dde = jitcdde(f, max_delay=bench_simulate.TAU, verbose=False, module_location=module)
    dde.constant_past(np.zeros(7), time=0.0)
    dde.set_integration_parameters(rtol=1e-8, atol=1e-12, max_step=0.01, first_step=1e-3)
    dde.initial_discontinuities_handled = True  # zero past, zero input at t = 0: smooth
    state = dde.integrate(bench_simulate.T)
    print(json.dumps({"body_acceleration": float(np.sqrt(state[4] / bench_simulate.T))}))


def _timed(args: list[str]) -> tuple[float, float]:
    t0 = time.perf_counter()
    out = subprocess.run(
        [sys.executable, *args], env=_env(), check=True, capture_output=True, text=True
    )
    wall = time.perf_counter() - t0
    text = out.stdout.strip()
    data = json.loads(text if text.startswith("{") else text.splitlines()[-1])
    if "rms" in data:
        return wall, data["rms"]["body_acceleration"]
    return wall, data.get("body_acceleration", float("nan"))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--worker", choices=("save", "fresh", "reuse"))
    ap.add_argument("--module", default="")
    args = ap.parse_args()
    if args.worker:
        _worker(args.worker, args.module)
        return
    print(f"cores: {os.cpu_count()}, load average {os.getloadavg()}")
    with tempfile.TemporaryDirectory() as tmp:
        module = str(Path(tmp) / "quarter_car_jitcdde.so")
        subprocess.run(
            [sys.executable, __file__, "--worker", "save", "--module", module],
            env=_env(), check=True, capture_output=True,
        )  # fmt: skip
        _timed(CLI)  # fills the byte-code cache, as an installed package has it
        jobs = {
            "delaysusp simulate --json": CLI,
            "JiTCDDE fresh (C generation + compile + run)": [__file__, "--worker", "fresh"],
            "JiTCDDE, compiled module reused": [__file__, "--worker", "reuse", "--module", module],
        }
        times: dict[str, list[float]] = {k: [] for k in jobs}
        rms: dict[str, float] = {}
        for _ in range(args.rounds):
            for name, cmd in jobs.items():
                wall, value = _timed(cmd)
                times[name].append(wall)
                rms[name] = value
    med = {k: statistics.median(v) for k, v in times.items()}
    for name in jobs:
        print(
            f"  {name}: median {med[name]:.3f} s, max {max(times[name]):.3f} s "
            f"(body acceleration RMS {rms[name]:.6f} m/s^2)"
        )
    ours, fresh, reused = med.values()
    print(
        f"  JiTCDDE fresh / delaysusp: {fresh / ours:.2f}x (goal >= 5); "
        f"JiTCDDE reused / delaysusp: {reused / ours:.2f}x (goal > 1)"
    )
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
