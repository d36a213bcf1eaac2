"""The notebook API of issue 10: ``dir(delaysusp)``, lazy exports, and the README's "Python use"."""

from __future__ import annotations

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
