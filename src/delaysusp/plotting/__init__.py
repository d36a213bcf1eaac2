"""Figures (matplotlib, Agg backend). The computing core never imports this package."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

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
