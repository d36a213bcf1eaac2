"""Progress reporting from the computing core: an optional callback, never a progress bar.

A long computation takes ``progress: ProgressCallback | None`` and calls
``progress(done, total)`` as work finishes. The CLI passes a tqdm bar
(:func:`delaysusp.cli.progress.progress_bar`); a notebook may pass anything,
or nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import TypeVar

T = TypeVar("T")

__all__ = ["ProgressCallback", "track"]

#: ``callback(done, total)``: ``done`` of ``total`` units of work are finished.
ProgressCallback = Callable[[int, int], None]


def track(
    items: Iterable[T], progress: ProgressCallback | None, total: int | None = None
) -> Iterator[T]:
    """Yield ``items``, reporting ``progress(k, total)`` after the k-th one is consumed."""
    if progress is None:
        yield from items
        return
    if total is None:
        items = list(items)
        total = len(items)
    progress(0, total)
    for k, item in enumerate(items, 1):
        yield item
        progress(k, total)
