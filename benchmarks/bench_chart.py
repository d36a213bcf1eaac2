"""Benchmark: a 400 x 400 (c_r, tau) stability chart; target < 5 s.

Run from the repository root::

    PYTHONPATH=src python benchmarks/bench_chart.py

Also times the spectral method on a few cells of the same chart (what a
chart by root computation alone would cost) and qpmr on one cell. Timings on
a shared 2-core machine are inflated by other load.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import time  # noqa: E402

import numpy as np  # noqa: E402

from delaysusp import PAPER_TABLE2, quarter_car_dde  # noqa: E402
from delaysusp.analysis.chart import stability_chart  # noqa: E402
from delaysusp.analysis.quasipoly import quarter_car_quasi_polynomial  # noqa: E402
from delaysusp.analysis.roots import count_unstable_roots  # noqa: E402
from delaysusp.model.axes import parse_axis  # noqa: E402


def main() -> None:
    print(f"load average: {os.getloadavg()}  (2 shared cores; numbers inflated by other load)")
    x, y = parse_axis("cr:500:3000:400"), parse_axis("tau:0:0.3:400")
    stability_chart(parse_axis("cr:500:3000:4"), parse_axis("tau:0:0.3:4"), PAPER_TABLE2)
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        chart = stability_chart(x, y, PAPER_TABLE2, spot_checks=8)
        times.append(time.perf_counter() - t0)
    ok = sum(c.agree for c in chart.spot_checks)
    print(
        f"400x400 (c_r, tau) chart: best {min(times):.3f} s, worst {max(times):.3f} s "
        f"(target < 5 s); {chart.fallback_cells} exact-fallback cells; spot checks {ok}/8 agree"
    )
    rng = np.random.default_rng(0)
    cells = [(float(rng.choice(x.values)), float(rng.choice(y.values))) for _ in range(20)]
    t0 = time.perf_counter()
    for cr, tau in cells:
        count_unstable_roots(quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(cr)), tau)
    per = (time.perf_counter() - t0) / len(cells)
    print(
        f"spectral RHP count per cell: {per * 1e3:.2f} ms -> whole chart by roots alone "
        f"~{per * x.count * y.count:.0f} s"
    )
    try:
        import qpmr
    except ImportError:
        print("qpmr not installed (pip install qpmr)")
        return
    t0 = time.perf_counter()
    for cr, tau in cells:
        qp = quarter_car_quasi_polynomial(PAPER_TABLE2.with_adjustable_damping(cr))
        coefs = np.zeros((2, len(qp.p)))
        coefs[0] = qp.p
        coefs[1, : len(qp.q)] = qp.q
        qpmr.qpmr(coefs, np.array([0.0, max(tau, 1e-3)]), region=(-5.0, 5.0, -1.0, 130.0))
    perq = (time.perf_counter() - t0) / len(cells)
    print(
        f"qpmr per cell (region Re in [-5, 5], Im in [-1, 130]): {perq * 1e3:.2f} ms -> "
        f"chart ~{perq * x.count * y.count:.0f} s; qpmr/spectral per cell {perq / per:.1f}; "
        f"qpmr-chart / our chart {perq * x.count * y.count / min(times):.0f}x"
    )


if __name__ == "__main__":
    main()
