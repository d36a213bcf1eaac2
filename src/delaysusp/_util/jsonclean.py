"""JSON-safe copies of result dictionaries (one definition for the CLI and the report)."""

from __future__ import annotations

import math
from typing import Any

__all__ = ["clean_json"]


def clean_json(obj: Any) -> Any:
    """A copy that :func:`json.dump` writes with ``allow_nan=False``.

    Non-finite floats become ``None`` (JSON ``null``: never ``NaN`` in output),
    tuples become lists, keys become strings, complex numbers become
    ``{"re": ..., "im": ...}`` and numpy scalars Python scalars.
    """
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): clean_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean_json(v) for v in obj]
    if isinstance(obj, complex):
        return {"re": clean_json(obj.real), "im": clean_json(obj.imag)}
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalar
        return clean_json(obj.item())
    return obj
