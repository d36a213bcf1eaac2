"""Start-up: what the fast commands import, and the replacements that keep them fast.

The import checks run a fresh interpreter and read ``sys.modules`` (not a
timing test: timings are in ``benchmarks/bench_startup.py``). Each numpy
replacement of a scipy routine is checked against that routine.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numpy.polynomial import polynomial as npoly

from delaysusp.analysis import realroots
from delaysusp.signals import comfort

SRC = Path(__file__).resolve().parents[1] / "src"
#: Heavy modules a fast command must not load (each costs 0.2-0.5 s of imports).
HEAVY = ("scipy.signal", "scipy.optimize", "scipy.linalg", "tqdm", "matplotlib", "numba")


def _loaded_after(code: str) -> dict:
    """``sys.modules`` names of the HEAVY list present after running ``code`` in a fresh process."""
    probe = (
        "import contextlib, io, json, sys\n"
        f"with contextlib.redirect_stdout(io.StringIO()):\n    {code}\n"
        f"print(json.dumps({{m: m in sys.modules for m in {HEAVY!r}}}))\n"
    )
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, env=env, check=True
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize(
    "module", ["delaysusp.cli.stability_cmd", "delaysusp.cli.roots_cmd", "delaysusp.cli.chart_cmd"]
)
def test_command_modules_import_no_heavy_module(module):
    loaded = _loaded_after(f"import {module}")
    assert not any(loaded.values()), loaded


@pytest.mark.parametrize("argv", [["stability", "--json"], ["roots", "--json"]])
def test_fast_commands_run_without_heavy_modules(argv):
    loaded = _loaded_after(f"from delaysusp.cli import main; main({argv!r})")
    assert not any(loaded.values()), loaded


def test_simulation_comfort_needs_no_scipy_signal():
    code = (
        "from delaysusp.signals.comfort import wk_discrete; wk_discrete(1e-3); "
        "import delaysusp.cli.simulate_cmd"
    )
    loaded = _loaded_after(code)
    assert not loaded["scipy.signal"] and not loaded["scipy.optimize"] and not loaded["tqdm"]


def test_simulate_json_loads_neither_numba_nor_scipy():
    """Issue 14: a single ``simulate --json`` (the block path and the modal W_k filter) is numpy only."""
    argv = ["simulate", "--tau", "0.02", "--cr", "1300", "--duration", "5", "--json"]
    loaded = _loaded_after(f"from delaysusp.cli import main; main({argv!r})")
    assert not any(loaded.values()), loaded


def test_progress_bar_imports_tqdm_only_when_drawn():
    code = (
        "from delaysusp.cli.progress import progress_bar\n"
        "    with progress_bar('x', quiet=True) as bar: pass"
    )
    assert not _loaded_after(code)["tqdm"]


# ---------------------------------------------------------------------------
# W_k without scipy.signal: numpy state space, first-order hold as scipy's
# ---------------------------------------------------------------------------


def test_wk_state_space_is_scipy_tf2ss():
    sps = pytest.importorskip("scipy.signal")
    a, b, c, d = sps.tf2ss(*comfort.wk_transfer_function())
    A, B, C, D = comfort.wk_state_space()
    np.testing.assert_allclose(A, a, rtol=1e-12, atol=0)
    np.testing.assert_allclose(B, b[:, 0], rtol=1e-12, atol=0)
    np.testing.assert_allclose(C, c[0], rtol=1e-12, atol=0)
    assert D == d[0, 0]


@pytest.mark.parametrize("dt", [1e-4, 1e-3, 2.5e-3, 0.01, 0.1, 0.5])
def test_wk_discrete_is_scipy_cont2discrete_foh(dt):
    sps = pytest.importorskip("scipy.signal")
    ss = sps.tf2ss(*comfort.wk_transfer_function())
    ad, bd, cd, dd, _ = sps.cont2discrete(ss, dt, method="foh")
    Ad, Bd, Cd, Dd = comfort.wk_discrete(dt)
    for ours, ref in ((Ad, ad), (Bd, bd[:, 0]), (Cd, cd[0])):
        np.testing.assert_allclose(ours, ref, rtol=1e-9, atol=1e-9 * np.max(np.abs(ref)))
    assert Dd == pytest.approx(dd[0, 0], rel=1e-9, abs=1e-300)


@pytest.mark.parametrize("dt", [1e-3, 4e-3])
def test_weighted_rms_fast_equals_scipy_discretized_filter(dt):
    # the same record through scipy's own FOH filter (dlsim): a_w to 1e-9; the
    # comparison with the analogue reference (lsim) is in test_comfort.py
    sps = pytest.importorskip("scipy.signal")
    rng = np.random.default_rng(7)  # random vibration plus a bump: broadband and transient
    t = np.arange(int(8.0 / dt)) * dt
    a = rng.normal(size=t.size) + 3.0 * np.exp(-(((t - 2.0) / 0.05) ** 2))
    # dlsim's zero state is the shifted FOH state x - Gamma2 u: rest only where u[0] = 0
    a[0] = 0.0
    ss = sps.tf2ss(*comfort.wk_transfer_function())
    *sysd, _ = sps.cont2discrete(ss, dt, method="foh")
    _, y, _ = sps.dlsim((*sysd, dt), a)
    ref = float(np.sqrt(np.mean(y[:, 0] ** 2)))
    # cont2discrete on the 8th-order controller canonical form carries ~1e-8 itself
    assert comfort.weighted_rms_fast(a, dt) == pytest.approx(ref, rel=1e-7)
    assert comfort.weighted_rms_fast(a, dt) == pytest.approx(comfort.weighted_rms(a, dt), rel=1e-9)


# ---------------------------------------------------------------------------
# Brent's method without scipy.optimize: the same iterates as brentq
# ---------------------------------------------------------------------------


def _bracketed_cases(n: int, seed: int = 3):
    rng = np.random.default_rng(seed)
    while n:
        c = rng.normal(size=int(rng.integers(2, 9))) * 10.0 ** rng.uniform(-5, 5)
        a, b = np.sort(rng.uniform(-3, 3, 2))
        fa, fb = npoly.polyval(a, c), npoly.polyval(b, c)
        if fa != 0 and np.sign(fa) != np.sign(fb):
            n -= 1
            yield c, float(a), float(b)


def test_brentq_port_equals_scipy_brentq_bitwise():
    brentq = pytest.importorskip("scipy.optimize").brentq
    eps = np.finfo(float).eps
    for c, a, b in _bracketed_cases(300):

        def f(t, c=c):
            return npoly.polyval(t, c)

        for xtol, rtol, maxiter in (
            (4e-16 * max(abs(a), abs(b)), 4 * eps, 400),  # what real_roots asks
            (1e-6, 1e-10, 100),
            (2e-12, 4 * eps, 3),  # stopped early: the same last iterate
        ):
            ref = brentq(f, a, b, xtol=xtol, rtol=rtol, maxiter=maxiter, disp=False)
            assert realroots._brentq(f, a, b, xtol, rtol, maxiter) == ref


def test_brentq_port_exact_ends_and_errors():
    assert realroots._brentq(lambda x: x - 1.0, 1.0, 2.0, 1e-12, 1e-15, 50) == 1.0
    assert realroots._brentq(lambda x: x - 2.0, 1.0, 2.0, 1e-12, 1e-15, 50) == 2.0
    with pytest.raises(ValueError, match="different signs"):
        realroots._brentq(lambda x: x * x + 1.0, -1.0, 1.0, 1e-12, 1e-15, 50)
    with pytest.raises(ValueError, match="NaN"):
        realroots._brentq(lambda x: math.nan, -1.0, 1.0, 1e-12, 1e-15, 50)


def test_real_roots_at_machine_precision():
    # Wilkinson-like cluster: roots 1..6 and a close pair
    roots = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 6.001]
    found = [r.x for r in realroots.real_roots(npoly.polyfromroots(roots), 0.0, 7.0)]
    np.testing.assert_allclose(found, roots, rtol=1e-9)


# ---------------------------------------------------------------------------
# Root locus by continuation: the same roots as an eigensolve at every delay
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(("cr", "count"), [(1300.0, 4), (2500.0, 3)])
def test_locus_continuation_equals_per_delay_eigensolves(cr, count):
    from delaysusp import PAPER_TABLE2, quarter_car_dde
    from delaysusp.analysis.locus import root_locus
    from delaysusp.analysis.roots import characteristic_roots, continued_roots

    dde = quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(cr))
    taus = np.linspace(0.0, 0.3, 31)
    locus = root_locus(dde, taus, count)
    assert np.all(locus.converged)
    for k, tau in enumerate(taus):
        ref = characteristic_roots(dde, float(tau), count)
        row = locus.roots[k][np.isfinite(locus.roots[k])]  # tau = 0: the ODE's few roots
        np.testing.assert_allclose(np.sort_complex(row), np.sort_complex(ref.roots), rtol=1e-12)
        assert locus.spectral_abscissa[k] == pytest.approx(
            ref.spectral_abscissa, rel=1e-12, abs=1e-14
        )
    # the continuation did the work at most delays (not the fallback every time)
    continued = [
        continued_roots(dde, float(t), locus.roots[k - 1], count) is not None
        for k, t in enumerate(taus[1:], 1)
    ]
    assert sum(continued) >= len(continued) // 2


def test_continuation_refuses_a_wrong_start():
    """Starts far from the roots: Newton lands elsewhere, the eigensolve check says no."""
    from delaysusp import PAPER_TABLE2, quarter_car_dde
    from delaysusp.analysis.roots import characteristic_roots, continued_roots

    dde = quarter_car_dde(PAPER_TABLE2.with_adjustable_damping(1300.0))
    right = characteristic_roots(dde, 0.1, 6).roots
    assert continued_roots(dde, 0.1, right[2:6], 4) is None  # the two rightmost left out
    ok = continued_roots(dde, 0.1, right[:4], 4)
    assert ok is not None and ok.converged


# ---------------------------------------------------------------------------
# Chart CSV written at once: the same text as row by row
# ---------------------------------------------------------------------------


def test_chart_csv_is_the_row_by_row_text():
    from delaysusp import PAPER_TABLE2
    from delaysusp.analysis.chart import stability_chart

    chart = stability_chart("cr:3000:500:13", "tau:0:0.29:17", PAPER_TABLE2, spot_checks=0)
    rows = [f"{chart.x.name},{chart.y.name},unstable_roots"]
    rows += [f"{x:.12g},{y:.12g},{c:d}" for x, y, c in chart.rows()]
    assert chart.to_csv() == "\n".join(rows) + "\n"


def test_roots_without_config_does_not_parse_toml():
    """tomllib (about 5 ms of imports) is loaded only when --config names a file."""
    probe = (
        "import contextlib, io, sys\n"
        "from delaysusp.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    main(['roots', '--json'])\n"
        "print('tomllib' in sys.modules)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, env=env, check=True
    )
    assert out.stdout.strip().splitlines()[-1] == "False"


def test_plain_simulate_imports_no_damper_model_nor_control_law():
    """The damper models and control laws (their dataclasses: ~20 ms) load only when used."""
    argv = ["simulate", "--tau", "0.02", "--cr", "1300", "--duration", "1", "--json"]
    names = ("delaysusp.model.dampers", "delaysusp.model.control_laws", "fractions")
    probe = (
        "import contextlib, io, json, sys\n"
        "from delaysusp.cli import main\n"
        f"with contextlib.redirect_stdout(io.StringIO()):\n    main({argv!r})\n"
        f"print(json.dumps([m for m in {names!r} if m in sys.modules]))\n"
    )
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, env=env, check=True
    )
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []


def test_damper_options_read_the_registry_when_shown_or_used(capsys):
    """``--help`` lists every model and its parameters; a bad model is named with the allowed ones."""
    from delaysusp.cli import main
    from delaysusp.model.dampers import DAMPER_MODELS

    with pytest.raises(SystemExit) as exc:  # argparse's --help exits 0 itself
        main(["simulate", "--help"])
    assert exc.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "{" + ",".join(DAMPER_MODELS) + "}" in text
    for name, cls in DAMPER_MODELS.items():
        for param in cls.parameter_names():
            if param != "adjustable_damping":
                assert param in text, (name, param)
    assert main(["simulate", "--damper-model", "nope"]) == 2
    err = capsys.readouterr().err
    assert "'nope'" in err and all(repr(name) in err for name in DAMPER_MODELS)
