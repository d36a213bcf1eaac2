"""The report as one self-contained HTML page (inline CSS, no script, PNG figures beside it)."""

from __future__ import annotations

import html
import re

from .blocks import Block
from .tables import Table

__all__ = ["render_html"]

_CSS = """
:root { color-scheme: light; }
* { box-sizing: border-box; }
body { font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #1d1f23;
  margin: 0; background: #f6f7f9; }
main { max-width: 1180px; margin: 0 auto; padding: 16px 24px 48px; background: #fff; }
h1 { font-size: 1.6em; margin: 0.4em 0 0.2em; }
h2 { font-size: 1.25em; margin-top: 2em; border-bottom: 2px solid #d8dde5; padding-bottom: 4px; }
nav { font-size: 0.92em; }
nav a { margin-right: 1em; white-space: nowrap; }
figure { margin: 1.2em 0; }
figure img { display: block; max-width: 100%; height: auto; border: 1px solid #e2e5ea; }
figcaption { font-size: 0.9em; color: #4a5160; margin-top: 4px; }
.table-wrap { max-width: 100%; overflow-x: auto; margin: 1em 0; }
table { border-collapse: collapse; width: 100%; font-size: 0.86em; }
caption { text-align: left; font-weight: 600; padding: 4px 0; }
th, td { border: 1px solid #d8dde5; padding: 3px 6px; vertical-align: top;
  overflow-wrap: break-word; }
td.status, td.short { white-space: nowrap; }
th { background: #eef1f5; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.agrees td.status { color: #1a7f37; }
tr.close td.status { color: #9a6700; }
tr.differs td.status { color: #c0362c; font-weight: 600; }
p.note { font-size: 0.88em; color: #4a5160; }
"""

_NUMERIC = re.compile(r"^[−+\-]?[0-9.,]+(e[−+\-]?[0-9]+)?\s*%?$|^—$|^∞$")


def _html_table(t: Table) -> str:
    esc = html.escape
    head = "".join(f"<th scope='col'>{esc(c.header)}</th>" for c in t.columns)
    body = []
    status_col = next((i for i, c in enumerate(t.columns) if c.key == "status"), None)
    for row in t.shown():
        cls = f" class='{esc(row[status_col])}'" if status_col is not None else ""
        tds = []
        for i, cell in enumerate(row):
            classes = []
            if _NUMERIC.match(cell):
                classes.append("num")
            if i == status_col:
                classes.append("status")
            elif len(cell) <= 6:
                classes.append("short")
            c = f" class='{' '.join(classes)}'" if classes else ""
            tds.append(f"<td{c}>{esc(cell)}</td>")
        body.append(f"<tr{cls}>{''.join(tds)}</tr>")
    note = f"<p class='note'>{esc(t.note)}</p>" if t.note else ""
    csv_link = f" <a href='{esc(t.name)}.csv'>(CSV)</a>"
    return (
        f"<div class='table-wrap'><table id='table-{esc(t.name)}'>"
        f"<caption>{esc(t.title)}{csv_link}</caption><thead><tr>{head}</tr></thead>"
        f"<tbody>{''.join(body)}</tbody></table></div>{note}"
    )


def render_html(blocks: list[Block], title: str) -> str:
    """One self-contained page (inline CSS, no script, figures as PNG files beside it)."""
    esc = html.escape
    nav = " ".join(
        f"<a href='#{esc(b.anchor)}'>{esc(b.text)}</a>" for b in blocks if b.kind == "h2"
    )
    parts = [
        "<!DOCTYPE html>",
        "<html lang='en'><head><meta charset='utf-8'>",
        "<meta name='viewport' content='width=device-width, initial-scale=1'>",
        f"<title>{esc(title)}</title><style>{_CSS}</style></head><body><main>",
        f"<h1>{esc(title)}</h1><nav>{nav}</nav>",
    ]
    for b in blocks:
        if b.kind == "h2":
            parts.append(f"<h2 id='{esc(b.anchor)}'>{esc(b.text)}</h2>")
        elif b.kind == "p":
            parts.append(f"<p>{esc(b.text)}</p>")
        elif b.kind == "ul":
            parts.append("<ul>" + "".join(f"<li>{esc(i)}</li>" for i in b.items) + "</ul>")
        elif b.kind == "table":
            parts.append(_html_table(b.table))
        elif b.kind == "figure":
            parts.append(
                f"<figure><img src='{esc(b.file)}' alt='{esc(b.text)}' loading='eager'>"
                f"<figcaption>{esc(b.text)}</figcaption></figure>"
            )
    parts.append("</main></body></html>\n")
    return "\n".join(parts)
