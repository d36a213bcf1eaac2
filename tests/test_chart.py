"""Stability charts: batched crossing method vs the exact analysis and the spectral method."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from delaysusp import PAPER_TABLE2
from delaysusp.analysis.chart import stability_chart
from delaysusp.analysis.roots import count_unstable_roots
from delaysusp.analysis.stability import quarter_car_stability
from delaysusp.model.axes import parse_axis
from delaysusp.model.quarter_car import quarter_car_dde

from ._strategies import quarter_cars


def test_every_stability_window_of_the_paper_case_is_on_the_chart():
    x, y = parse_axis("cr:500:3000:251"), parse_axis("tau:0:0.3:301")
    chart = stability_chart(x, y, PAPER_TABLE2, spot_checks=0)
    col = int(np.flatnonzero(np.isclose(x.values, 1300.0))[0])
    analysis = quarter_car_stability(PAPER_TABLE2.with_adjustable_damping(1300.0), 0.3)
    assert len(analysis.stable_delay_intervals) == 4  # [0, .0257], ..., [.2211, .2233]
    stable = chart.unstable_roots[:, col] == 0
    half = 0.5 * (y.values[1] - y.values[0])
    for lo, hi in analysis.stable_delay_intervals:
        inside = (y.values > lo) & (y.values < hi)
        assert inside.any() and np.all(stable[inside])
    outside = np.ones(y.count, dtype=bool)
    for lo, hi in analysis.stable_delay_intervals:
        outside &= (y.values < lo - half) | (y.values > hi + half)
    assert not np.any(stable[outside])


def test_chart_columns_match_scalar_analysis():
    x, y = parse_axis("cr:0:4000:41"), parse_axis("tau:0:0.5:251")
    chart = stability_chart(x, y, PAPER_TABLE2, spot_checks=0)
    for i, cr in enumerate(x.values):
        an = quarter_car_stability(PAPER_TABLE2.with_adjustable_damping(float(cr)), 0.5)
        ref = [an.unstable_roots_at(float(t)) for t in y.values]
        assert list(chart.unstable_roots[:, i]) == ref, cr


def test_delay_independent_region_matches_exact_bound():
    x, y = parse_axis("cr:0:2000:81"), parse_axis("tau:0:0.3:31")
    chart = stability_chart(x, y, PAPER_TABLE2, spot_checks=0)
    (lo, hi), *_ = (iv.to_list() for iv in chart.delay_independent_cr)
    assert lo == 0.0 and hi is not None
    inside = x.values < hi - 1e-6
    assert np.array_equal(chart.delay_independent[inside], np.ones(inside.sum(), bool))
    assert not np.any(chart.delay_independent[x.values > hi + 1e-6])
    assert np.all(chart.unstable_roots[:, inside] == 0)


cars = quarter_cars()


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(car=cars)
@pytest.mark.slow
def test_stiffness_tau_chart_vs_spectral_method(car):
    x, y = parse_axis("k2:10000:60000:6"), parse_axis("tau:0.002:0.3:5")
    chart = stability_chart(x, y, car, spot_checks=0)
    for i, k2 in enumerate(x.values):
        c = car.__class__(**{**car.to_dict(), "suspension_stiffness": float(k2)})
        an = quarter_car_stability(c, 0.3)
        for j, t in enumerate(y.values):
            if any(abs(sw.tau - t) < 1e-4 for sw in an.switches):
                continue
            assert chart.unstable_roots[j, i] == count_unstable_roots(quarter_car_dde(c), float(t))


def test_two_model_parameters_at_fixed_delay():
    x, y = parse_axis("cr:500:3000:6"), parse_axis("m2:250:500:4")
    chart = stability_chart(x, y, PAPER_TABLE2, tau=0.05, spot_checks=3)
    assert chart.unstable_roots.shape == (4, 6)
    assert all(c.agree for c in chart.spot_checks)
    for i, cr in enumerate(x.values):
        for j, m2 in enumerate(y.values):
            car = PAPER_TABLE2.__class__(
                **{**PAPER_TABLE2.to_dict(), "adjustable_damping": cr, "sprung_mass": m2}
            )
            assert chart.unstable_roots[j, i] == count_unstable_roots(quarter_car_dde(car), 0.05)
    assert len(set(chart.unstable_roots.ravel())) > 1  # the plane is not trivially uniform


def test_spot_checks_and_csv_layout():
    x, y = parse_axis("cr:500:3000:11"), parse_axis("tau:0:0.3:7")
    chart = stability_chart(x, y, PAPER_TABLE2, spot_checks=5, seed=1)
    assert len(chart.spot_checks) == 5 and not chart.spot_check_mismatches
    lines = chart.to_csv().splitlines()
    assert lines[0] == "cr,tau,unstable_roots"
    assert len(lines) == 1 + 11 * 7
    a, b, c = lines[1 + 7 * 3 + 2].split(",")
    assert float(a) == pytest.approx(x.values[3], rel=1e-12)
    assert float(b) == pytest.approx(y.values[2], rel=1e-12)
    assert int(c) == chart.unstable_roots[2, 3]


@pytest.mark.parametrize(
    ("xs", "ys", "tau", "match"),
    [
        ("cr:0:1:3", "adjustable_damping:0:1:3", None, "both axes"),
        ("cr:0:1:3", "k2:1:2:3", None, "fixed tau"),
        ("cr:0:1:3", "tau:0:1:3", 0.1, "tau is an axis"),
    ],
)
def test_bad_chart_arguments(xs, ys, tau, match):
    with pytest.raises(ValueError, match=match):
        stability_chart(parse_axis(xs), parse_axis(ys), PAPER_TABLE2, tau=tau)


def test_plot_writes_png(tmp_path):
    from delaysusp.plotting.chart import plot_stability_chart

    chart = stability_chart(
        parse_axis("cr:500:3000:26"), parse_axis("tau:0:0.3:31"), PAPER_TABLE2, spot_checks=0
    )
    fig, ax = plot_stability_chart(chart)
    path = tmp_path / "c.png"
    fig.savefig(path)
    assert path.stat().st_size > 10_000
    assert len(ax.lines) > 4  # crossing curves drawn
