"""Figures (matplotlib). The computing core never imports this package.

No backend is selected here: a library that calls ``matplotlib.use()`` takes a
notebook off its inline backend. The CLI selects Agg for itself
(:func:`delaysusp.cli.common.figures_to_files`); :func:`save_figure` writes a
file with whatever backend is active, with or without a display.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["save_figure"]


def save_figure(fig, path: str | Path, *, dpi: int = 130) -> Path:
    """Write ``fig`` atomically to ``path`` (format from the suffix: png, svg, pdf) and close it."""
    import matplotlib.pyplot as plt

    from .._util.fileio import atomic_write

    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    try:
        with atomic_write(path, "wb") as fh:
            fig.savefig(fh, format=fmt, dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    return path
