"""The report as markdown: the same blocks as the HTML page, GitHub tables, images beside it."""

from __future__ import annotations

from .blocks import Block
from .tables import Table

__all__ = ["render_markdown"]


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _md_table(t: Table) -> list[str]:
    out = [f"**{t.title}** ([CSV]({t.name}.csv))", ""]
    out.append("| " + " | ".join(_md_cell(c.header) for c in t.columns) + " |")
    out.append("|" + "|".join("---" for _ in t.columns) + "|")
    out += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in t.shown()]
    out.append("")
    if t.note:
        out += [f"_{t.note}_", ""]
    return out


def render_markdown(blocks: list[Block], title: str) -> str:
    """The same content as markdown (GitHub tables, images linked beside it)."""
    out = [f"# {title}", ""]
    for b in blocks:
        if b.kind == "h2":
            out += [f"## {b.text}", ""]
        elif b.kind == "p":
            out += [b.text, ""]
        elif b.kind == "ul":
            out += [f"* {i}" for i in b.items] + [""]
        elif b.kind == "table":
            out += _md_table(b.table)
        elif b.kind == "figure":
            out += [f"![{b.text}]({b.file})", "", f"_{b.text}_", ""]
    return "\n".join(out)
