"""Progress bars on stderr (tqdm), silenced by ``--quiet``."""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator
from typing import TypeVar

from tqdm import tqdm

T = TypeVar("T")

__all__ = ["progress"]


def progress(
    items: Iterable[T],
    *,
    total: int | None = None,
    desc: str = "",
    quiet: bool = False,
    unit: str = "it",
) -> Iterator[T]:
    """Iterate with a progress bar and ETA on stderr unless ``quiet``."""
    if quiet:
        yield from items
        return
    yield from tqdm(
        items, total=total, desc=desc, unit=unit, file=sys.stderr, dynamic_ncols=True, leave=False
    )
