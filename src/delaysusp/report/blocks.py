"""The report as a list of blocks that both renderers (HTML, markdown) draw the same way."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

from .tables import Table

if TYPE_CHECKING:
    from .figures import ReportFigure

__all__ = ["Block", "BlockKind", "h2", "p", "ul", "table", "figure"]

#: What a block is: a section heading, a paragraph, a bullet list, a table or a figure.
BlockKind = Literal["h2", "p", "ul", "table", "figure"]


@dataclass(frozen=True)
class Block:
    """One piece of the report.

    Attributes
    ----------
    kind : BlockKind
    text : str
        Heading, paragraph, table title or figure caption.
    items : list of str
        Bullets of a ``ul``.
    table : Table or None
    file : str
        Image file of a ``figure``, relative to the report.
    anchor : str
        Link target of an ``h2``.
    """

    kind: BlockKind
    text: str = ""
    items: list[str] = field(default_factory=list)
    table: Table | None = None
    file: str = ""
    anchor: str = ""


def h2(text: str, anchor: str) -> Block:
    return Block("h2", text, anchor=anchor)


def p(text: str) -> Block:
    return Block("p", text)


def ul(items) -> Block:
    return Block("ul", items=list(items))


def table(t: Table) -> Block:
    return Block("table", t.title, table=t)


def figure(f: ReportFigure) -> Block:
    return Block("figure", f.caption, file=f.file)
