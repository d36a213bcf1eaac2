"""The notebook API of issue 10: ``dir(delaysusp)``, lazy exports, and the README's "Python use"."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

import delaysusp as ds

README = Path(__file__).resolve().parents[1] / "README.md"


def test_dir_lists_exactly_the_public_names():
    assert dir(ds) == sorted(ds.__all__)
    assert "importlib" not in dir(ds) and "_EXPORTS" not in dir(ds)


@pytest.mark.parametrize("name", sorted(set(ds.__all__) - {"__version__"}))
def test_every_public_name_resolves_to_its_documented_object(name):
    obj = getattr(ds, name)
    assert obj is not None
    assert getattr(obj, "__doc__", None), f"{name} has no docstring"


def test_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'simulate_law'"):
        ds.simulate_law  # noqa: B018  (removed: simulate(..., law=) is the one path)


def test_import_is_lazy():
    """``import delaysusp`` loads no numpy, scipy or numba until a name is used."""
    code = "import sys, delaysusp; print(sorted(m for m in ('numpy', 'scipy', 'numba') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def _readme_blocks(section: str) -> list[tuple[str, str]]:
    """``(language, text)`` of the fenced blocks in README section ``## section``."""
    text = README.read_text(encoding="utf-8")
    start = text.index(f"## {section}\n")
    end = text.find("\n## ", start + 1)
    body = text[start : end if end > 0 else None]
    return re.findall(r"```(\w+)\n(.*?)```", body, flags=re.S)


def test_readme_python_use_runs_and_prints_what_it_shows(capsys):
    """The README's "Python use" example is code: it runs, and prints exactly its output block."""
    import matplotlib

    matplotlib.use("Agg")  # the example draws a figure; tests have no display
    blocks = _readme_blocks("Python use")
    code = next(t for lang, t in blocks if lang == "python")
    shown = next(t for lang, t in blocks if lang == "text")
    assert len(code.strip().splitlines()) <= 12
    namespace: dict = {}
    exec(compile(code, "README.md (Python use)", "exec"), namespace)  # noqa: S102
    assert capsys.readouterr().out == shown
    fig = namespace["fig"]
    assert len(fig.axes) == 3  # body acceleration, travel, tire load
    # the printed critical delay is the paper's (0.025 s rounded; ours 0.025670 s, eq. 30)
    assert namespace["stability"].critical_delay == pytest.approx(0.025670, abs=5e-7)


def test_study_results_have_short_reprs():
    """Issue 10: a notebook shows one line per result, not arrays."""
    car = ds.QuarterCar.paper()
    batch = ds.simulate_batch(car, [0.0, 0.01], ds.SpeedBump(), 1.0)
    law = ds.law_stability(car, ds.Skyhook(2000.0, semiactive=False), 0.3)
    spec = ds.SweepSpec(
        ds.parse_axis("cr:500:900:2", control=True),
        ds.parse_axis("tau:0:0.01:2"),
        car,
        ds.ConstantDamping(),
        ds.SpeedBump(),
        1.0,
    )
    sweep = ds.run_sweep(spec)
    for obj, words in [
        (batch, "2 runs"),
        (law, f"critical delay {law.analysis.critical_delay:.6f} s"),
        (sweep, "4 points, 4 computed, 0 reused, complete"),
    ]:
        text = repr(obj)
        assert words in text and "\n" not in text and len(text) < 160, text
