"""Versions for the report's reproducibility note and results.json."""

from __future__ import annotations

import platform

__all__ = ["environment"]


def environment() -> dict:
    """delaysusp, Python, NumPy, SciPy and platform versions."""
    import numpy
    import scipy

    from .. import __version__

    return {
        "delaysusp": __version__,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "platform": platform.platform(),
    }
