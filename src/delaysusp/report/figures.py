"""Figures of the reproduction report (:mod:`delaysusp.studies.paper`), drawn with matplotlib.

Each :class:`ReportFigure` knows how to draw itself from a
:class:`~delaysusp.studies.paper.PaperStudy`; :data:`REPORT_FIGURES` holds
them by role, so the prose places a figure by attribute, not by file name.
The backend is the caller's choice (the CLI selects Agg); figures are saved
and closed, never shown.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from concurrent.futures import Executor
from dataclasses import dataclass, field, replace
from pathlib import Path

import matplotlib.pyplot as plt

from .._util.progress import ProgressCallback
from ..model.outputs import OUTPUTS, Quantity
from ..plotting import fixed_margins
from ..plotting.chart import plot_stability_chart
from ..plotting.roots import plot_spectral_abscissa
from ..plotting.timefreq import plot_band_power, plot_frequency_response, plot_spectrograms
from ..plotting.timeseries import plot_time_series
from ..signals.timefreq import Spectrogram
from ..studies.paper import CR_STABLE, CR_UNSTABLE, DampingCase, PaperStudy
from ..studies.paper.data import PAPER_SPECTROGRAM_FIGURE

__all__ = [
    "ReportFigure",
    "ReportFigures",
    "REPORT_FIGURES",
    "HELPER_SHARE",
    "save_report_figures",
    "draw_figures",
]

DPI = 100


@dataclass(frozen=True)
class ReportFigure:
    """One PNG of the report: file name, caption, how to draw it, the paper figure it redoes."""

    name: str
    caption: str
    draw: Callable[[PaperStudy], object] = field(repr=False, compare=False)
    paper: str = ""

    @property
    def file(self) -> str:
        return f"{self.name}.png"


@dataclass(frozen=True)
class ReportFigures:
    """Every figure of the report, by role; iterating yields them in the order they are drawn."""

    fig3: ReportFigure
    fig4: ReportFigure
    spectrograms: tuple[ReportFigure, ...]  # Figs. 5-7, one per output
    band_power: ReportFigure
    root_locus: ReportFigure
    stability_chart: ReportFigure
    frequency_responses: tuple[ReportFigure, ReportFigure]  # c_r = 800, 1300
    real_damper: ReportFigure | None = None  # issue 15: the limit cycle of a saturated damper

    def __iter__(self) -> Iterator[ReportFigure]:
        yield self.fig3
        yield self.fig4
        yield from self.spectrograms
        yield self.band_power
        yield self.root_locus
        yield self.stability_chart
        yield from self.frequency_responses
        if self.real_damper is not None:
            yield self.real_damper

    def __len__(self) -> int:
        return sum(1 for _ in self)


def _time_series(d: DampingCase, xlim: float | None = None):
    results = [c.simulation for c in d.cases]
    fig, axes = plot_time_series(results, title=f"c_r = {d.cr:g} N·s/m over the bump, 10 km/h")
    if xlim is not None:
        for ax in axes:
            ax.set_xlim(0, xlim)
    return fig


def _inner_slices(spec: Spectrogram, n_samples: int, fs: float) -> Spectrogram:
    """Only the slices whose window lies inside the record (no edge artefact at the cut)."""
    half = 0.5 * spec.segment_length / fs
    keep = (spec.times >= half - 1e-12) & (spec.times <= n_samples / fs - half + 1e-12)
    return replace(spec, times=spec.times[keep], energy=spec.energy[:, keep])


def _spectrogram(study: PaperStudy, signal: Quantity):
    grid = {}
    for s in study.spectra_of(signal.name):
        r = study.cr_unstable.case(s.tau).simulation
        grid[(signal.name, s.tau)] = _inner_slices(s.spectrogram, r.t.size, 1 / r.dt)
    fig, _ = plot_spectrograms(grid, crossings_hz=study.crossings_hz, fmax=100.0)
    return fig


def _band_power(study: PaperStudy):
    name = OUTPUTS[0].name  # body acceleration
    fig, _ = plot_band_power({s.tau: s.band_power for s in study.spectra_of(name)}, signal=name)
    return fig


def _root_locus(study: PaperStudy):
    fig, ax = plot_spectral_abscissa(study.locus, study.cr_unstable.stability)
    ax.set_ylim(-4, 4)
    return fig


def _operating_points(ax, study: PaperStudy, tau_max: float) -> None:
    first = {True: True, False: True}
    for c in study.bump_cases:
        if c.tau > tau_max:
            continue
        ok = c.stable
        ax.plot(
            c.cr,
            c.tau,
            "o" if ok else "X",
            ms=7,
            mfc="tab:green" if ok else "tab:red",
            mec="k",
            zorder=5,
            label=("paper's case, stable" if ok else "paper's case, unstable")
            if first[ok]
            else None,
        )
        first[ok] = False


def _stability_chart(study: PaperStudy):
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.2))
    # fixed margins [inch], set before the colorbars take their share of each panel:
    # constrained layout measured every label twice per save (1.2-1.8 s of this figure)
    fixed_margins(fig, left=0.6, right=0.55, bottom=0.5, top=0.3, wspace=0.13)
    for ax, chart in zip(axes, study.charts, strict=True):
        plot_stability_chart(chart, ax=ax)
        _operating_points(ax, study, chart.y.stop)
        ax.legend(loc="upper right", fontsize=7, framealpha=0.9)
        ax.set_title(
            f"τ up to {chart.y.stop:g} s: roots with Re s > 0 (white = stable)", fontsize=9
        )
    return fig


def _frequency_response(study: PaperStudy, d: DampingCase):
    crossings = study.crossings_hz if d is study.cr_unstable else ()
    fig, _ = plot_frequency_response(list(d.responses), crossings_hz=crossings)
    fig.suptitle(f"exact frequency response, c_r = {d.cr:g} N·s/m", fontsize=10)
    return fig


def _real_damper(study: PaperStudy):
    from ..plotting.limit_cycle import plot_limit_cycles

    return plot_limit_cycles(study.real_damper.record())


def _spectrogram_figure(q: Quantity) -> ReportFigure:
    n = PAPER_SPECTROGRAM_FIGURE[q.name]
    return ReportFigure(
        f"fig{n}_spectrogram_{q.name}",
        f"Fig. {n} redone: spectrogram of {q.title}, "
        "c_r = 1300 N·s/m, one colour scale for the three delays; dashed: crossing "
        "frequencies ω_i/2π (0-100 Hz shown; slices whose window runs past the record's ends "
        "are left out).",
        lambda study: _spectrogram(study, q),
        f"Fig. {n}",
    )


REPORT_FIGURES = ReportFigures(
    fig3=ReportFigure(
        f"fig3_time_series_cr{CR_STABLE:g}",
        "Fig. 3 redone: c_r = 800 N·s/m over the bump at 10 km/h, τ = 0, 0.4, 0.8, 1.2 s "
        "(first 6 s of the 10 s run).",
        lambda study: _time_series(study.cr_stable, xlim=6),
        "Fig. 3",
    ),
    fig4=ReportFigure(
        f"fig4_time_series_cr{CR_UNSTABLE:g}",
        "Fig. 4 redone: c_r = 1300 N·s/m, τ = 0.024, 0.025, 0.026 s; the last grows without bound.",
        lambda study: _time_series(study.cr_unstable),
        "Fig. 4",
    ),
    spectrograms=tuple(_spectrogram_figure(q) for q in OUTPUTS),
    band_power=ReportFigure(
        f"band_power_{OUTPUTS[0].name}",
        "Band power of body acceleration over time, c_r = 1300 N·s/m (legend: share of energy).",
        _band_power,
    ),
    root_locus=ReportFigure(
        f"root_locus_cr{CR_UNSTABLE:g}",
        "Added: rightmost characteristic root's real part vs delay, c_r = 1300 N·s/m "
        "(spectral method), with the analytic crossing delays (dashed) and stable windows (green).",
        _root_locus,
    ),
    stability_chart=ReportFigure(
        "stability_chart",
        "Added: (c_r, τ) stability chart, Table 2 car; left the whole delay range of the paper, "
        "right a zoom on the critical delay; markers: the paper's operating points.",
        _stability_chart,
    ),
    frequency_responses=(
        ReportFigure(
            f"frequency_response_cr{CR_STABLE:g}",
            "Added: exact frequency response (no Padé), road displacement to the three outputs, "
            "c_r = 800 N·s/m; the ripples every 1/τ Hz are the delayed force's phase winding.",
            lambda study: _frequency_response(study, study.cr_stable),
        ),
        ReportFigure(
            f"frequency_response_cr{CR_UNSTABLE:g}",
            "Added: exact frequency response, c_r = 1300 N·s/m; dotted: unstable (not a steady "
            "state); dashed: crossing frequencies.",
            lambda study: _frequency_response(study, study.cr_unstable),
        ),
    ),
    real_damper=ReportFigure(
        f"limit_cycle_cr{CR_UNSTABLE:g}",
        "Added: c_r = 1300 N·s/m with the damper force saturating at 2000 N. Amplitude of the "
        "self-excited oscillation against τ: describing-function prediction (dashed) and the "
        "periodic orbit at 0.026 s by collocation (star); right: the linear model's growth "
        "rate σ, whose oscillation grows like e^{σt} without bound.",
        _real_damper,
    ),
)


def save_report_figures(
    study: PaperStudy,
    out_dir: str | Path,
    *,
    progress: ProgressCallback | None = None,
    executor: Executor | None = None,
) -> ReportFigures:
    """Draw every figure of :data:`REPORT_FIGURES` into ``out_dir`` as PNG.

    Parameters
    ----------
    study : PaperStudy
    out_dir : str or Path
        Existing directory.
    progress : callable, optional
        ``progress(done, total)`` after each figure.
    executor : concurrent.futures.Executor, optional
        Draws the figures of :data:`HELPER_SHARE` meanwhile (a helper process:
        :func:`delaysusp.report.worker.report_worker`); the files are the same.

    Returns
    -------
    ReportFigures
    """
    out_dir = Path(out_dir)
    total = len(REPORT_FIGURES)
    names = [f.name for f in REPORT_FIGURES]
    helper = [n for k, n in enumerate(names) if k in HELPER_SHARE] if executor is not None else []
    # the helper's figures need neither the half/full-car margins nor the limit cycle:
    # without them it unpickles the study without importing scipy.linalg and scipy.optimize
    light = replace(study, vehicle_margins=None, real_damper=None)
    pending = executor.submit(draw_figures, light, helper, str(out_dir)) if helper else None
    done = 0
    try:
        for fig_def in REPORT_FIGURES:
            if fig_def.name in helper:
                continue
            _save(fig_def, study, out_dir)
            done += 1
            if progress is not None:
                progress(done, total)
    finally:
        try:
            drawn = pending.result() if pending is not None else []
        except Exception:  # the helper died (or failed): its share here
            drawn = draw_figures(study, helper, str(out_dir))
    if progress is not None and drawn:
        progress(done + len(drawn), total)
    return REPORT_FIGURES


#: Positions in :data:`REPORT_FIGURES` of the figures a helper process draws, when there is one:
#: about half the drawing time (fig. 4, the spectrograms of figs. 6 and 7, the root locus,
#: the c_r = 1300 frequency response).
HELPER_SHARE = frozenset({1, 3, 4, 6, 9})


def _save(fig_def: ReportFigure, study: PaperStudy, out_dir: Path) -> None:
    fig = fig_def.draw(study)
    try:
        # zlib level 1: the same pixels, 10 % larger files, a tenth of the drawing time saved
        fig.savefig(out_dir / fig_def.file, dpi=DPI, pil_kwargs={"compress_level": 1})
    finally:
        plt.close(fig)


def draw_figures(study: PaperStudy, names: list[str], out_dir: str) -> list[str]:
    """Draw the figures of :data:`REPORT_FIGURES` named ``names`` into ``out_dir``; their names.

    What a helper process runs for :func:`save_report_figures`.
    """
    wanted = set(names)
    for fig_def in REPORT_FIGURES:
        if fig_def.name in wanted:
            _save(fig_def, study, Path(out_dir))
    return list(names)
