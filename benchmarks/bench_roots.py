"""Benchmark: rightmost roots at one delay, ours vs qpmr, side by side in one run.

Run from the repository root::

    PYTHONPATH=src python benchmarks/bench_roots.py

Both methods get the closed-form quasi-polynomial of the paper's c_r = 1300
case (eq. 16-17) and the same region: every root with Re s >= -1.5 / tau
(finitely many for this retarded equation), Im in [0, 400] rad/s for qpmr.
BLAS is pinned to one thread (small dense matrices; the machine is shared).
Timings on a shared 2-core machine are inflated by other load.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from delaysusp import PAPER_TABLE2, quarter_car_dde  # noqa: E402
from delaysusp.analysis.quasipoly import quarter_car_quasi_polynomial  # noqa: E402
from delaysusp.analysis.roots import characteristic_roots  # noqa: E402


def best_of(fn, repeat: int = 7) -> tuple[float, float]:
    fn()  # warm-up
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), statistics.median(times)


def main() -> None:
    car = PAPER_TABLE2.with_adjustable_damping(1300.0)
    dde = quarter_car_dde(car)
    qp = quarter_car_quasi_polynomial(car)
    try:
        import qpmr
    except ImportError:
        qpmr = None
        print("qpmr not installed (pip install qpmr): only our timings")
    print(f"load average: {os.getloadavg()}  (2 shared cores; numbers inflated by other load)")
    header = (
        f"{'tau [s]':>8} {'task':>22} {'ours best/median [ms]':>22} "
        f"{'qpmr best/median [ms]':>22} {'qpmr/ours':>9} {'max |diff|':>10} {'N':>4}"
    )
    print(header)
    for tau in (0.024, 0.026, 0.1, 0.3):
        b4, m4 = best_of(lambda t=tau: characteristic_roots(dde, t, 4))
        print(f"{tau:8.3f} {'4 rightmost':>22} {b4 * 1e3:10.2f} / {m4 * 1e3:8.2f}")
        re_cut = -1.5 / tau
        ours = characteristic_roots(dde, tau, count=None, re_min=re_cut)
        bo, mo = best_of(lambda t=tau, r=re_cut: characteristic_roots(dde, t, None, re_min=r))
        line = f"{tau:8.3f} {'region Re>=-1.5/tau':>22} {bo * 1e3:10.2f} / {mo * 1e3:8.2f}"
        if qpmr is not None:
            coefs = np.zeros((2, len(qp.p)))
            coefs[0] = qp.p
            coefs[1, : len(qp.q)] = qp.q
            region = (re_cut - 5, 5.0, -1.0, 400.0)
            delays = np.array([0.0, tau])

            def run_qpmr(c=coefs, d=delays, reg=region):
                return qpmr.qpmr(c, d, region=reg)[0]

            bq, mq = best_of(run_qpmr)
            ref = run_qpmr()
            ref = ref[(ref.imag >= -1e-6) & (ref.real >= re_cut)]
            diff = max(float(np.min(np.abs(ref - r))) for r in ours.roots)
            line += (
                f" {bq * 1e3:12.2f} / {mq * 1e3:7.2f} {bq / bo:9.2f} {diff:10.1e}"
                f" {ours.nodes:4d}  ({ours.roots.size} roots, qpmr {ref.size})"
            )
        print(line)


if __name__ == "__main__":
    main()
