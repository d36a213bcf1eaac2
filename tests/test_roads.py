"""Road inputs: eq. (39) bump, ISO 8608 spectrum, derivatives, breakpoints, CSV profiles."""

import math

import numpy as np
import pytest

from delaysusp.model.roads import (
    ISO8608_GD_N0,
    KMH,
    ISO8608Road,
    ProfileRoad,
    SineRoad,
    SpeedBump,
    StepRoad,
    SweptSineRoad,
)

ROADS = [
    SpeedBump(height=0.08, length=0.4, speed_m_s=10 * KMH, start=0.3),
    StepRoad(height=0.02, start=0.4),
    SineRoad(amplitude=0.01, frequency=2.0, start=0.1),
    SweptSineRoad(amplitude=0.01, f_start=1.0, f_end=5.0, sweep_time=2.0, start=0.2),
    ISO8608Road("C", speed_m_s=15.0, seed=3),
    ProfileRoad(np.linspace(0, 5, 21), 0.01 * np.sin(np.linspace(0, 5, 21)), speed_m_s=5.0),
]


def test_bump_eq39_shape():
    bump = SpeedBump(height=0.06, length=0.5, speed_m_s=10 * KMH, start=1.0)
    assert bump.frequency == pytest.approx(10 / 3.6 / 0.5)  # f = v / L, eq. (39)
    tl = bump.crossing_time
    t = np.array([0.0, 1.0, 1.0 + tl / 2, 1.0 + tl, 1.0 + 1.5 * tl])
    np.testing.assert_allclose(bump.displacement(t), [0, 0, 0.06, 0, 0], atol=1e-15)
    # q = h (1 - cos 2 pi f t) / 2 at a quarter of the bump is h / 2
    assert bump.displacement(1.0 + tl / 4) == pytest.approx(0.03)
    np.testing.assert_allclose(bump.breakpoints(10.0), [1.0, 1.0 + tl])
    assert bump.breakpoints(1.1).tolist() == [1.0]


@pytest.mark.parametrize("road", ROADS, ids=lambda r: type(r).__name__)
def test_velocity_is_derivative(road):
    t = np.linspace(0.01, 3.0, 997)
    bps = road.breakpoints(4.0)
    t = t[np.min(np.abs(t[:, None] - np.r_[bps, -9][None, :]), axis=1) > 1e-3]
    d = 1e-6
    fd = (road.displacement(t + d) - road.displacement(t - d)) / (2 * d)
    scale = max(np.max(np.abs(fd)), 1e-12)
    np.testing.assert_allclose(road.velocity(t), fd, atol=1e-5 * scale)


@pytest.mark.parametrize("road", ROADS, ids=lambda r: type(r).__name__)
def test_scalar_and_array_inputs(road):
    t = np.array([0.0, 0.5, 1.0])
    arr = road.displacement(t)
    assert arr.shape == (3,)
    assert [float(road.displacement(x)) for x in t] == pytest.approx(arr.tolist())
    assert isinstance(road.to_dict()["kind"], str)


def test_iso8608_variance_matches_psd_integral():
    road = ISO8608Road("D", speed_m_s=20.0, seed=1, harmonics=400, ramp_time=0.0)
    g0, n0 = ISO8608_GD_N0["D"], 0.1
    # int G_d(n0) (n/n0)^-2 dn over [n_min, n_max]
    expected = g0 * n0**2 * (1 / road.n_min - 1 / road.n_max)
    assert np.sum(road._amp**2) / 2 == pytest.approx(expected, rel=1e-3)
    x = np.linspace(0, 4000, 80001)
    assert np.var(road.profile(x)) == pytest.approx(expected, rel=0.1)


def test_iso8608_classes_and_seeds():
    t = np.linspace(0, 5, 501)
    a = ISO8608Road("A", speed_m_s=10.0, seed=7).displacement(t)
    b = ISO8608Road("B", speed_m_s=10.0, seed=7).displacement(t)
    np.testing.assert_allclose(b, 2 * a, rtol=1e-12, atol=1e-15)  # G_d x4 per class
    again = ISO8608Road("A", speed_m_s=10.0, seed=7).displacement(t)
    other = ISO8608Road("A", speed_m_s=10.0, seed=8).displacement(t)
    assert np.array_equal(a, again)
    assert not np.allclose(a, other)
    assert a[0] == 0.0  # fade-in from a level road


def test_step_is_right_continuous():
    s = StepRoad(height=0.02, start=0.5)
    assert s.displacement(0.5) == 0.02
    assert s.displacement(0.5 - 1e-12) == 0.0


def test_profile_from_csv(tmp_path):
    path = tmp_path / "p.csv"
    d = np.linspace(10, 20, 41)
    h = 0.02 * np.cos(d)
    rows = "".join(f"{a},{b}\n" for a, b in zip(d, h, strict=True))
    path.write_text("distance_m,height_m\n" + rows)
    road = ProfileRoad.from_csv(path, speed_m_s=5.0, start=1.0)
    assert road.duration == pytest.approx(2.0)
    # sample points are reproduced (shifted to start at 0)
    np.testing.assert_allclose(road.displacement(1.0 + (d - 10) / 5.0), h - h[0], atol=1e-12)
    assert road.displacement(0.5) == 0.0
    assert road.breakpoints(10).tolist() == [1.0, 3.0]
    bad = tmp_path / "bad.csv"
    bad.write_text("0,0\n1,x\n")
    with pytest.raises(ValueError, match="bad.csv:2"):
        ProfileRoad.from_csv(bad, speed_m_s=1.0)
    with pytest.raises(ValueError, match="cannot read"):
        ProfileRoad.from_csv(tmp_path / "missing.csv", speed_m_s=1.0)


@pytest.mark.parametrize(
    "text,line",
    [
        ("distance_m,height_m\n0,0\n1,0.01,5\n2,0\n", 3),  # a third column
        ("0,0\n1,0.01,\n2,0\n", 2),  # a trailing comma is a third (empty) column
        ("distance_m,height_m,speed\n0,0,1\n1,0.01,1\n", 1),  # a header of three
        ("# comment\n\n0,0\n1\n", 4),  # one column
    ],
)
def test_profile_rows_have_exactly_two_columns(tmp_path, text, line):
    path = tmp_path / "p.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=rf"p.csv:{line}: expected 2 columns"):
        ProfileRoad.from_csv(path, speed_m_s=1.0)


def test_profile_header_after_comments_and_blank_lines(tmp_path):
    path = tmp_path / "p.csv"
    path.write_text("# measured 2024\n\ndistance_m,height_m\n0,0.5\n1,0.51\n\n2,0.5\n")
    road = ProfileRoad.from_csv(path, speed_m_s=1.0)
    assert road.distance.tolist() == [0.0, 1.0, 2.0]
    np.testing.assert_allclose(road.height, [0.0, 0.01, 0.0], atol=1e-12)


@pytest.mark.parametrize(
    "make",
    [
        lambda: SpeedBump(height=-0.1),
        lambda: SpeedBump(length=0),
        lambda: SpeedBump(speed_m_s=math.nan),
        lambda: ISO8608Road("Z"),
        lambda: ISO8608Road("A", speed_m_s=-1),
        lambda: SineRoad(frequency=0),
        lambda: ProfileRoad([0, 0], [1, 2], speed_m_s=1.0),
    ],
)
def test_invalid_parameters(make):
    with pytest.raises(ValueError):
        make()
