"""The library selects no matplotlib backend; the CLI selects Agg for itself (issue 10, item 4).

Each check runs in a fresh interpreter: the backend is process-wide state, and
this test process may have loaded matplotlib already.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import delaysusp

PNG = b"\x89PNG\r\n\x1a\n"


def _python(code: str, **env: str) -> str:
    """Run ``code`` in a fresh interpreter without a display; return its stdout."""
    environ = {
        k: v for k, v in os.environ.items() if k not in ("MPLBACKEND", "DISPLAY", "WAYLAND_DISPLAY")
    }
    src = str(Path(delaysusp.__file__).parents[1])  # this tree, whatever is installed
    environ["PYTHONPATH"] = os.pathsep.join(filter(None, [src, environ.get("PYTHONPATH")]))
    environ.update(env)
    done = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        env=environ,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_importing_plotting_keeps_the_users_backend():
    out = _python(
        """
        import matplotlib
        before = matplotlib.get_backend()
        import delaysusp.plotting
        print(before, matplotlib.get_backend())
        """,
        MPLBACKEND="svg",
    )
    assert out == "svg svg"


def test_save_figure_needs_no_display(tmp_path):
    path = tmp_path / "f.png"
    _python(
        f"""
        import matplotlib.pyplot as plt
        from delaysusp.plotting import save_figure
        fig, ax = plt.subplots()
        ax.plot([0, 1], [1, 0])
        save_figure(fig, {str(path)!r})
        """
    )
    assert path.read_bytes()[:8] == PNG


@pytest.mark.parametrize("loaded", [False, True], ids=["matplotlib-not-loaded", "loaded"])
def test_the_cli_selects_agg_and_restores_the_environment(loaded):
    out = _python(
        f"""
        import os
        if {loaded}:
            import matplotlib
            matplotlib.use("svg")
        from delaysusp.cli.common import figures_to_files
        with figures_to_files():
            import matplotlib
            inside = matplotlib.get_backend()
        print(inside.lower(), os.environ["MPLBACKEND"])
        """,
        MPLBACKEND="svg",
    )
    assert out == "agg svg"


def test_a_cli_figure_is_written_under_another_backend(tmp_path):
    path = tmp_path / "roots.png"
    code = f"from delaysusp.cli import main; print(main(['roots', '--out', {str(path)!r}]))"
    assert _python(code, MPLBACKEND="svg").splitlines()[-1] == "0"
    assert path.read_bytes()[:8] == PNG
