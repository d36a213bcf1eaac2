"""Progress bars on stderr (tqdm) for the CLI, silenced by ``--quiet``.

The computing core reports through a :data:`~delaysusp._util.progress.ProgressCallback`;
this module turns it into a bar.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator

from .._util.progress import ProgressCallback

__all__ = ["progress_bar"]


@contextlib.contextmanager
def progress_bar(
    desc: str, *, quiet: bool = False, unit: str = "it"
) -> Iterator[ProgressCallback | None]:
    """A ``callback(done, total)`` drawing a bar with ETA on stderr (``None`` when ``quiet``)."""
    if quiet:
        yield None
        return
    from tqdm import tqdm

    bar: list = []

    def update(done: int, total: int) -> None:
        if not bar:
            bar.append(
                tqdm(
                    total=total,
                    desc=desc,
                    unit=unit,
                    file=sys.stderr,
                    dynamic_ncols=True,
                    leave=False,
                )
            )
        b = bar[0]
        if b.total != total:
            b.total = total
        b.update(done - b.n)

    try:
        yield update
    finally:
        if bar:
            bar[0].close()
