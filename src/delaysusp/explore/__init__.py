"""``delaysusp explore``: an interactive explorer of one case in the browser (Bokeh server).

The state and its computation (:mod:`.state`: pure Python, the library's
functions only; its fields :mod:`.fields`, its results :mod:`.point`, its
chart and the chart's cache :mod:`.chart`) are apart from the page
(:mod:`.app`: Bokeh widgets and figures) and the server (:mod:`.server`). Bokeh is an optional dependency
(the ``explore`` extra), imported only by the page and the server; the names
below are imported on first use, so the CLI's option list loads no analysis.
"""

import importlib

_EXPORTS = {
    "ExploreState": "state",
    "ExploreInputError": "fields",
    "PointResult": "point",
    "Field": "fields",
    "PAPER_CASES": "cases",
    "ROADS": "cases",
    "serve": "server",
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
