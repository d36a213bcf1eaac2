"""Render and write the reproduction report: one offline HTML page, markdown, PNG, CSV, JSON.

:func:`report_blocks` turns a :class:`~delaysusp.studies.paper.PaperStudy` into a
list of blocks (headings, text, tables, figures) that :func:`render_html` and
:func:`render_markdown` both render, so the two say the same.
:func:`write_report` builds the whole directory beside its destination and
renames it into place at the end: a run interrupted half-way leaves no
half-written report at ``DIR``, and a previous report there is replaced
whole.
"""

from __future__ import annotations

import contextlib
import errno
import html
import json
import math
import os
import re
import shutil
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from .._util.jsonclean import clean_json
from ..model.outputs import OUTPUT_NAMES
from ..studies.paper import (
    BAND_EDGES,
    COMFORT_ROAD_CLASS,
    COMFORT_SPEED_KMH,
    CR_STABLE,
    CR_UNSTABLE,
    SEGMENT_CHECK_TAU,
    TABLE4_DELAYS,
    TAU_MAX,
    PaperStudy,
    Table,
    compare_with_paper,
    environment,
    paper_claims,
    report_tables,
)

__all__ = [
    "MARKER",
    "Block",
    "report_blocks",
    "render_html",
    "render_markdown",
    "write_report",
    "WRITE_STEPS_AFTER_FIGURES",
    "NotAReportError",
    "is_replaceable",
    "check_writable_parent",
    "comparison_counts_text",
    "crossing_direction_text",
    "lift_off_cases",
]

#: File that marks a directory as a delaysusp report (only such a directory is replaced).
MARKER = ".delaysusp-report"


class NotAReportError(FileExistsError):
    """The output directory exists, is not empty and is not a delaysusp report."""


@dataclass(frozen=True)
class Block:
    """One piece of the report: ``kind`` is h2, h3, p, ul, table or figure."""

    kind: str
    text: str = ""
    items: list[str] = field(default_factory=list)
    table: Table | None = None
    file: str = ""
    anchor: str = ""


def _h2(text, anchor):
    return Block("h2", text, anchor=anchor)


def _p(text):
    return Block("p", text)


def _ul(items):
    return Block("ul", items=list(items))


def _table(t: Table):
    return Block("table", t.title, table=t)


def _fig(file: str, caption: str):
    return Block("figure", caption, file=file)


def _ms(tau: float) -> str:
    return f"{1000 * tau:.3f} ms"


def _bound_up(x: float, digits: int = 1) -> str:
    """``x`` rounded up to ``digits`` decimals: the printed number is an upper bound."""
    q = 10**digits
    v = math.ceil(x * q) / q
    while v < x:  # float round-off in the division
        v += 1 / q
    return f"{v:.{digits}f}"


def _bound_down(x: float, digits: int = 1) -> str:
    """``x`` rounded down to ``digits`` decimals: the printed number is a lower bound."""
    q = 10**digits
    v = math.floor(x * q) / q
    while v > x:
        v -= 1 / q
    return f"{v:.{digits}f}"


def _ordinal(k: int) -> str:
    if 10 <= k % 100 <= 20:
        return f"{k}th"
    return f"{k}{ {1: 'st', 2: 'nd', 3: 'rd'}.get(k % 10, 'th') }"


def _join(items: list[str]) -> str:
    if len(items) <= 2:
        return " and ".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def crossing_direction_text(a) -> str:
    """Which crossings push roots into the right half-plane (+1) and which pull them back (−1).

    Generated from each crossing's ``direction`` (``sgn F′(ω_i)``); crossings
    are ranked fastest first.
    """
    cs = sorted(a.crossings, key=lambda c: -c.omega)
    if not cs:
        return "no crossing: no root ever reaches the imaginary axis."
    rank = {id(c): k for k, c in enumerate(cs, start=1)}

    def which(d: int) -> str:
        group = [c for c in cs if c.direction == d]
        freqs = _join([f"{c.omega:.2f}" for c in group]) + " rad/s"
        ranks = _join([_ordinal(rank[id(c)]) for c in group]) + " fastest"
        sign = {1: "+1", -1: "−1"}.get(d)
        return f"ω = {freqs} ({ranks}, direction {sign})" if d else f"ω = {freqs} ({ranks})"

    dirs = {c.direction for c in cs}
    parts = []
    if 1 in dirs:
        parts.append("A root pair enters the right half-plane at every delay τ_i,k of " + which(1))
    if -1 in dirs:
        parts.append("one leaves it at every delay of " + which(-1))
    if 0 in dirs:
        parts.append("roots touch the axis without crossing at " + which(0))
    n = len(cs)
    return (
        f"{n} crossing frequenc{'y' if n == 1 else 'ies'}. "
        + "; ".join(parts)
        + ". The car is stable where the running count of right half-plane roots is zero."
    )


def comparison_counts_text(rows) -> str:
    """``"41 printed numbers (+1 result ...): 13 agree ..., 21 within 3 %, 7 differ"``.

    Only rows of numbers the paper prints are counted; results it states
    without a number (status ``"not printed"``) are named apart, so the
    status counts add up to the total.
    """
    printed = [r for r in rows if r.status != "not printed"]
    unprinted = len(rows) - len(printed)
    counts = {s: sum(r.status == s for r in printed) for s in ("agrees", "close", "differs")}
    extra = (
        f" (+{unprinted} result{'s' if unprinted != 1 else ''} the paper states without a number)"
        if unprinted
        else ""
    )
    return (
        f"{len(printed)} printed numbers{extra}: {counts['agrees']} agree within the paper's "
        f"rounding, {counts['close']} within 3 %, {counts['differs']} differ"
    )


def lift_off_cases(study: PaperStudy) -> list[tuple[float, float]]:
    """Cases ``(c_r, tau)`` whose unloading ``max k1(z1 − q)`` exceeds the static wheel load."""
    return [
        k
        for k, r in study.simulations.items()
        if r.tire_liftoff_ratio is not None and r.tire_liftoff_ratio > 1.0
    ]


def _lift_off_text(study: PaperStudy, lift) -> str:
    sims = study.simulations
    peak_abs = max(r.tire_load_peak_ratio for r in sims.values())
    known = [r for r in sims.values() if r.tire_liftoff_ratio is not None]
    if not known:
        return (
            "Not in the paper: the peak |dynamic tire load| reaches "
            f"{peak_abs:.2f} times the static wheel load (no series kept to tell "
            "compression from unloading)."
        )
    head = (
        f"Not in the paper: the dynamic tire load k1(z1 − q) unloads the tire by more than "
        f"the static wheel load in {len(lift)} of the {len(sims)} cases"
    )
    if lift:
        crs = sorted({cr for cr, _ in lift})
        cases = "; ".join(
            f"c_r = {cr:g} at τ = " + ", ".join(f"{t:g}" for c, t in lift if c == cr) + " s"
            for cr in crs
        )
        worst = max(sims[c].tire_liftoff_ratio for c in lift)
        head += (
            f" ({cases}; unloading up to {worst:.2f} times the static load), so the tire would briefly leave the road "
            "over this bump; the linear model, like the paper's, ignores lift-off"
        )
    else:
        head += ": the tire stays on the road"
    return (
        head
        + f". (The cases table also gives the peak |k1(z1 − q)| / static, up to {peak_abs:.2f}: "
        "it includes the compression on the bump, so on its own it does not mean lift-off.)"
    )


def _later_windows_text(later, tc: float) -> str:
    if not later:
        return f"No delay beyond τ* = {_ms(tc)} is stable again (up to {TAU_MAX:g} s)."
    widths = [hi - lo for lo, hi in later]
    shrinking = all(b < a for a, b in zip(widths, widths[1:], strict=False))
    return (
        f"Longer delays are stable again in {len(later)} window"
        + ("s" if len(later) > 1 else "")
        + " the paper does not report: "
        + "; ".join(f"{_ms(lo)} to {_ms(hi)} ({1000 * (hi - lo):.1f} ms wide)" for lo, hi in later)
        + ". A design should not count on them: a damper there is stable only while its "
        "delay stays inside the window"
        + (", and the windows narrow as the delay grows." if shrinking and len(later) > 1 else ".")
    )


def report_blocks(study: PaperStudy, figures) -> list[Block]:
    """The report's content, in order.

    Parameters
    ----------
    study : PaperStudy
    figures : sequence of ReportFigure
        As returned by :func:`delaysusp.report.figures.save_report_figures`.
    """
    rows = compare_with_paper(study)
    tables = report_tables(study, rows)
    claims = paper_claims(study)
    fig = {f.name: f for f in figures}
    a8, a13 = study.stability[CR_STABLE], study.stability[CR_UNSTABLE]
    tc = study.critical_delay
    first = a13.crossings[0]
    di = " ∪ ".join(map(str, a13.delay_independent_gain or []))
    windows = a13.stable_delay_intervals
    later = list(windows[1:])
    cells = [r for r in rows if r.quantity.startswith("Table") and "growth" not in r.quantity]
    worst_cell = max(abs(r.rel_diff) for r in cells)
    t3 = [r for r in cells if r.quantity.startswith("Table 3")]
    worst3 = max(abs(r.rel_diff) for r in t3)
    holds = sum(c.holds for c in claims)
    low_share = min(
        float(study.band_powers[(n, t)].share[0]) for n in OUTPUT_NAMES for t in TABLE4_DELAYS
    )
    lift = lift_off_cases(study)
    blow = study.rightmost[(CR_UNSTABLE, 0.026)].roots[0]
    b: list[Block] = []

    b.append(_h2("What this report shows", "summary"))
    b.append(
        _p(
            "The study of Wang, Luo & Zhang (2023), 'Time-Frequency Stability Analysis of "
            "Semi-Active Suspension System', Automotive Engineer 2023(8): 21-29, recomputed "
            "by delaysusp from the model equation alone: a quarter car whose adjustable "
            "damping c_r acts with a delay τ (the damper's response time). Every number the "
            "paper prints stands beside ours at the end, with the reason for any difference."
        )
    )
    b.append(
        _ul(
            [
                f"c_r = 800 N·s/m is safe for any delay: the car is stable for every τ ≥ 0 "
                f"whenever the delayed damping is below the instantaneous base damping "
                f"c2 = {study.car.base_damping:g} N·s/m (c_r in {di} N·s/m).",
                f"c_r = 1300 N·s/m is stable only while the damper answers within "
                f"τ* = {_ms(tc)} (the paper: 0.025 s). At τ* a wheel-hop oscillation at "
                f"{first.frequency_hz:.2f} Hz ({first.omega:.4f} rad/s) loses its damping.",
                _later_windows_text(later, tc),
                f"Tables 3 and 4 are reproduced within {_bound_up(100 * worst3)} % (Table 3) "
                f"and {_bound_up(100 * worst_cell)} % (all {len(cells)} cells), with a bump "
                "the paper does not describe (height and length fitted, see below); "
                f"{holds} of {len(claims)} findings the paper states in words hold.",
                f"Near the critical delay (Figs. 5-7) the 0-20 Hz band carries at least "
                f"{_bound_down(100 * low_share, 2)} % of each signal's energy, as the paper "
                "says.",
                "The paper's cos θ = −0.7192 is a misprint for −0.7692 = −c2/c_r; its critical "
                "delay is rounded down to 1 ms.",
                _lift_off_text(study, lift),
            ]
        )
    )

    b.append(_h2("Model, parameters and road", "model"))
    b.append(
        _p(
            "Eq. (1) of the paper: body mass m2 on spring k2 and base damper c2 over a wheel "
            "m1 on a tire k1; the adjustable damper adds the force c_r (ż2 − ż1) evaluated τ "
            "seconds earlier. The speed bump is eq. (39), q = h (1 − cos 2πft)/2 with f = v/L, "
            "driven at 10 km/h. The paper prints neither h nor L nor the length of the "
            "simulation over which it takes RMS values; the values below reproduce its "
            "Tables 3 and 4 (all RMS values scale with h)."
        )
    )
    b.append(_table(tables["parameters"]))

    b.append(_h2("Stability: which delays are safe", "stability"))
    b.append(
        _p(
            "Sections 3.1-3.2 of the paper, done in full. At τ = 0 the Routh-Hurwitz table "
            "decides. A delay can only change stability where a root pair crosses the "
            "imaginary axis at s = ±iω; ω is a positive root of F(ω) = |P(iω)|² − |Q(iω)|² "
            "(eq. 22), the phase θ comes from eq. (23), the delays from "
            "τ_i,k = (θ_i + 2kπ)/ω_i (eq. 24) and the direction from sgn F′(ω_i). "
            f"Delays are analysed up to {TAU_MAX:g} s."
        )
    )
    b.append(_table(tables["stability_summary"]))
    b.append(
        _p(
            f"c_r = {CR_STABLE:g} N·s/m: F has no positive root, so no root can ever reach the "
            f"imaginary axis; the car stays stable whatever the delay "
            f"({'confirmed' if a8.delay_independent else 'NOT confirmed'}). "
            + f"c_r = {CR_UNSTABLE:g} N·s/m: "
            + crossing_direction_text(a13)
        )
    )
    b.append(_table(tables["crossings"]))
    b.append(_table(tables["stable_windows"]))
    b.append(
        _p(
            "Each segment between two switches is re-counted below by an independent method "
            "(Chebyshev collocation of the delay equation, which knows nothing of F, θ or "
            f"eq. 24), up to {SEGMENT_CHECK_TAU:g} s. At τ* − 0.1 ms the spectral method finds "
            f"{study.critical_checks['spectral_unstable_roots_before']} and at τ* + 0.1 ms "
            f"{study.critical_checks['spectral_unstable_roots_after']} roots with Re s > 0."
        )
    )
    b.append(_table(tables["delay_segments"]))
    if "root_locus_cr1300" in fig:
        b.append(_fig(fig["root_locus_cr1300"].file, fig["root_locus_cr1300"].caption))
        b.append(
            _p(
                "Read it as the decay rate of the slowest-dying vibration: below zero every "
                "disturbance dies out, above zero one grows. The curve (spectral method) "
                "crosses zero exactly at the dashed analytic delays."
            )
        )
    if "stability_chart" in fig:
        b.append(_fig(fig["stability_chart"].file, fig["stability_chart"].caption))
        b.append(
            _p(
                "Left of the green dash-dotted line (c_r < c2) the car is stable for every "
                "delay. Above it the stable region near τ = 0 narrows quickly as c_r grows: "
                "the more damping is delayed, the faster the damper must answer."
            )
        )

    b.append(_h2("Fig. 3 and Table 3: c_r = 800 N·s/m over the bump", "table3"))
    b.append(
        _p(
            "The car drives over the bump at 10 km/h (the tire reaches it at "
            f"{study.road.start:g} s). All four delays are stable, as the analysis says. "
            "A delay changes how the after-shake decays (next table) and so the RMS values: "
            "delay is not simply harmful here."
        )
    )
    b.append(_fig(fig["fig3_time_series_cr800"].file, fig["fig3_time_series_cr800"].caption))
    b.append(_table(tables["table3"]))

    b.append(_h2("Fig. 4 and Table 4: c_r = 1300 N·s/m near the critical delay", "table4"))
    b.append(
        _p(
            f"τ = 0.024 and 0.025 s lie below τ* = {_ms(tc)}: the after-shake decays, more "
            f"slowly at 0.025 s. At 0.026 s the {blow.imag / (2 * math.pi):.1f} Hz oscillation "
            f"grows by a factor 2 every {math.log(2) / blow.real:.2f} s: RMS values then "
            "depend on how long one simulates, so the growth column of 0.026 s measures the "
            "window as much as the car."
        )
    )
    b.append(_fig(fig["fig4_time_series_cr1300"].file, fig["fig4_time_series_cr1300"].caption))
    b.append(_table(tables["table4"]))
    b.append(_table(tables["cases"]))

    b.append(_h2("Figs. 5-7: time-frequency analysis near the critical delay", "timefreq"))
    edges = ", ".join(f"{lo:g}-{hi:g}" for lo, hi in zip(BAND_EDGES, BAND_EDGES[1:], strict=False))
    b.append(
        _p(
            "Short-time Fourier transform (Hann window, 75 % overlap, energy-preserving "
            f"scaling) of each signal; bands {edges} Hz and 100 Hz to Nyquist. The "
            "energy sits at the body mode (~1.3 Hz) and the wheel mode (~15 Hz, where the "
            "critical crossing is): both inside 0-20 Hz."
        )
    )
    for name in OUTPUT_NAMES:
        f = next(x for x in figures if x.name.endswith(f"spectrogram_{name}"))
        b.append(_fig(f.file, f.caption))
    if "band_power_body_acceleration" in fig:
        f = fig["band_power_body_acceleration"]
        b.append(_fig(f.file, f.caption))
    b.append(_table(tables["band_power"]))

    b.append(_h2("Frequency response and ride comfort (added)", "response"))
    b.append(
        _p(
            "The exact steady-state gain from road height to each output, "
            "H(iω) = C (iωI − A − B e^{−iωτ})⁻¹ E, with the delay kept exact. Peaks at the "
            "body (~1.3 Hz) and wheel (~12-15 Hz) modes; with c_r = 1300 N·s/m the wheel "
            "peak sharpens as τ approaches τ*, the frequency-domain face of the instability."
        )
    )
    for cr in (CR_STABLE, CR_UNSTABLE):
        f = fig.get(f"frequency_response_cr{cr:g}")
        if f is not None:
            b.append(_fig(f.file, f.caption))
    b.append(
        _p(
            "Comfort as a passenger feels it: ISO 2631-1 weights vertical acceleration "
            "with W_k (most sensitive at 4-8 Hz) before taking the RMS, a_w. Over the bump "
            f"(transient) and on a stationary ISO 8608 class {COMFORT_ROAD_CLASS} road at "
            f"{COMFORT_SPEED_KMH:g} km/h (from the exact response)."
        )
    )
    b.append(_table(tables["comfort"]))
    b.append(
        _p(
            "The gains behind the figures are in frequency_response.csv "
            f"({len(tables['frequency_response'].rows)} frequencies)."
        )
    )

    b.append(_h2("Paper vs computed", "paper-vs-computed"))
    b.append(
        _p(
            comparison_counts_text(rows) + ". "
            "'rel. diff.' is (ours − paper)/|paper|. Misprints are documented with proofs "
            "in docs/paper-notes.md of the delaysusp repository."
        )
    )
    b.append(_table(tables["paper_vs_computed"]))
    b.append(_table(tables["claims"]))

    b.append(_h2("How this was made", "reproducibility"))
    env = environment()
    b.append(
        _p(
            "Command: delaysusp reproduce --out DIR. "
            + ", ".join(f"{k} {v}" for k, v in env.items())
            + f". Computing took {sum(study.seconds.values()):.1f} s. All numbers are in "
            "results.json, every table as CSV beside this page."
        )
    )
    return b


# ---------------------------------------------------------------------------
# rendering
# ---------------------------------------------------------------------------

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


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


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
            t = b.table
            out += [f"**{t.title}** ([CSV]({t.name}.csv))", ""]
            out.append("| " + " | ".join(_md_cell(c.header) for c in t.columns) + " |")
            out.append("|" + "|".join("---" for _ in t.columns) + "|")
            out += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in t.shown()]
            out.append("")
            if t.note:
                out += [f"_{t.note}_", ""]
        elif b.kind == "figure":
            out += [f"![{b.text}]({b.file})", "", f"_{b.text}_", ""]
    return "\n".join(out)


# ---------------------------------------------------------------------------
# writing, with atomic replacement of the directory
# ---------------------------------------------------------------------------

#: Steps :func:`write_report` reports through ``on_step`` after the figures (one step each).
WRITE_STEPS_AFTER_FIGURES = 3

TITLE = "Delayed semi-active suspension: the paper's study reproduced"


def is_replaceable(path: Path) -> bool:
    """``path`` is absent, an empty directory, or an earlier report (has :data:`MARKER`)."""
    if not path.exists():
        return True
    if not path.is_dir():
        return False
    return (path / MARKER).is_file() or not any(path.iterdir())


def _remove_stale_partials(parent: Path, name: str) -> None:
    """Remove leftovers of killed runs into the same directory (their process is gone)."""
    for p in parent.glob(f".{name}.partial-*"):
        m = re.search(r"\.partial-(\d+)-", p.name)
        if not m:
            continue
        pid = int(m.group(1))
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(p, ignore_errors=True)
        except PermissionError:
            pass


def _publish_modes(out: Path) -> None:
    """World-readable report: 0755 directories, 0644 files (mkdtemp makes 0700).

    Applied to the finished temporary directory just before it is renamed into
    place, so the report never appears at its final name with private modes.
    """
    os.chmod(out, 0o755)
    for root, dirs, files in os.walk(out):
        for d in dirs:
            os.chmod(os.path.join(root, d), 0o755)
        for f in files:
            os.chmod(os.path.join(root, f), 0o644)


def check_writable_parent(out: str | Path) -> None:
    """Raise :class:`OSError` unless a report directory can be created at ``out``.

    Probes the nearest existing ancestor of ``out`` with a temporary
    directory, so an impossible destination fails before the study runs.
    """
    out = Path(out).absolute()
    base = out.parent
    while not base.exists():
        if base.parent == base:
            break
        base = base.parent
    if not base.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, f"{base} is not a directory")
    try:
        probe = tempfile.mkdtemp(prefix=f".{out.name}.probe-", dir=base)
    except OSError as exc:
        raise OSError(exc.errno, f"cannot create a directory in {base} ({exc.strerror})") from None
    os.rmdir(probe)


def write_report(
    study: PaperStudy,
    out_dir: str | Path,
    *,
    on_step: Callable[[str], None] | None = None,
) -> dict:
    """Write the whole report into ``out_dir``, replacing a previous report there.

    Everything is written into a hidden directory beside ``out_dir`` and
    renamed into place at the end; on any error or interruption that
    directory is removed and ``out_dir`` is left as it was.

    Parameters
    ----------
    study : PaperStudy
    out_dir : str or Path
        Destination; must not exist, be empty, or hold an earlier report
        (a directory with the :data:`MARKER` file).
    on_step : callable, optional
        Called with a label after each figure and each of
        :data:`WRITE_STEPS_AFTER_FIGURES` later steps.

    Returns
    -------
    dict
        ``{"dir": Path, "html": Path, "markdown": Path, "json": Path, "files": [...]}``.

    Raises
    ------
    NotAReportError
        ``out_dir`` exists and is something else (never deleted).
    """
    from .figures import save_report_figures

    out = Path(out_dir).absolute()
    if not is_replaceable(out):
        raise NotAReportError(
            f"{out} exists and is not a delaysusp report (no {MARKER} file); "
            "choose a new or empty directory"
        )
    parent = out.parent
    parent.mkdir(parents=True, exist_ok=True)
    _remove_stale_partials(parent, out.name)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.partial-{os.getpid()}-", dir=parent))
    tick = on_step or (lambda _label: None)
    try:
        figures = save_report_figures(study, tmp, on_step=tick)
        rows = compare_with_paper(study)
        tables = report_tables(study, rows)
        for t in tables.values():
            (tmp / f"{t.name}.csv").write_text(t.to_csv(), encoding="utf-8")
        tick("tables (CSV)")
        blocks = report_blocks(study, figures)
        (tmp / "report.md").write_text(render_markdown(blocks, TITLE), encoding="utf-8")
        (tmp / "report.html").write_text(render_html(blocks, TITLE), encoding="utf-8")
        tick("report.html, report.md")
        files = sorted(p.name for p in tmp.iterdir()) + ["results.json"]
        results = {
            "generator": "delaysusp reproduce",
            "environment": environment(),
            "paper": "Wang, Luo & Zhang 2023, Automotive Engineer 2023(8): 21-29",
            "paper_vs_computed": [r.to_dict() for r in rows],
            "claims": [c.to_dict() for c in paper_claims(study)],
            "study": study.to_dict(),
            # the frequency-response grid is in frequency_response.csv only (size)
            "tables": {k: t.to_dict() for k, t in tables.items() if k != "frequency_response"},
            "files": files,
        }
        text = json.dumps(clean_json(results), indent=1, allow_nan=False, ensure_ascii=False)
        (tmp / "results.json").write_text(text + "\n", encoding="utf-8")
        (tmp / MARKER).write_text("written by delaysusp reproduce\n", encoding="utf-8")
        tick("results.json")
        _publish_modes(tmp)  # the modes it keeps under its final name
        # swap: the old report moves aside, the new one takes its name, the old one goes
        if out.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=parent))
            os.rename(out, old / "report")
            try:
                os.rename(tmp, out)
            except BaseException:
                os.rename(old / "report", out)  # put the previous report back
                raise
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(tmp, out)
    except BaseException:
        with contextlib.suppress(OSError):
            shutil.rmtree(tmp, ignore_errors=True)
        raise
    return {
        "dir": out,
        "html": out / "report.html",
        "markdown": out / "report.md",
        "json": out / "results.json",
        "files": files,
    }
