"""Figures of the reproduction report (:mod:`delaysusp.studies.paper`): matplotlib, Agg backend."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..model.outputs import OUTPUT_NAMES  # noqa: E402
from ..plotting.chart import plot_stability_chart  # noqa: E402
from ..plotting.roots import plot_spectral_abscissa  # noqa: E402
from ..plotting.timefreq import plot_band_power, plot_frequency_response, plot_spectrograms  # noqa: E402
from ..plotting.timeseries import plot_time_series  # noqa: E402
from ..signals.timefreq import Spectrogram  # noqa: E402
from ..studies.paper import (  # noqa: E402
    CR_STABLE,
    CR_UNSTABLE,
    SIGNAL_TITLES,
    SPECTROGRAM_FIGURE,
    TABLE3_DELAYS,
    TABLE4_DELAYS,
    PaperStudy,
)

__all__ = ["ReportFigure", "REPORT_FIGURES", "save_report_figures"]

DPI = 100


@dataclass(frozen=True)
class ReportFigure:
    """One PNG of the report: file name, caption and the paper figure it redoes (if any)."""

    name: str
    caption: str
    paper: str = ""

    @property
    def file(self) -> str:
        return f"{self.name}.png"


REPORT_FIGURES = [
    ReportFigure(
        "fig3_time_series_cr800",
        "Fig. 3 redone: c_r = 800 N·s/m over the bump at 10 km/h, τ = 0, 0.4, 0.8, 1.2 s "
        "(first 6 s of the 10 s run).",
        "Fig. 3",
    ),
    ReportFigure(
        "fig4_time_series_cr1300",
        "Fig. 4 redone: c_r = 1300 N·s/m, τ = 0.024, 0.025, 0.026 s; the last grows without bound.",
        "Fig. 4",
    ),
    *(
        ReportFigure(
            f"fig{SPECTROGRAM_FIGURE[name]}_spectrogram_{name}",
            f"Fig. {SPECTROGRAM_FIGURE[name]} redone: spectrogram of {SIGNAL_TITLES[name]}, "
            "c_r = 1300 N·s/m, one colour scale for the three delays; dashed: crossing "
            "frequencies ω_i/2π (0-100 Hz shown; slices whose window runs past the record's ends "
            "are left out).",
            f"Fig. {SPECTROGRAM_FIGURE[name]}",
        )
        for name in OUTPUT_NAMES
    ),
    ReportFigure(
        "band_power_body_acceleration",
        "Band power of body acceleration over time, c_r = 1300 N·s/m (legend: share of energy).",
    ),
    ReportFigure(
        "root_locus_cr1300",
        "Added: rightmost characteristic root's real part vs delay, c_r = 1300 N·s/m "
        "(spectral method), with the analytic crossing delays (dashed) and stable windows (green).",
    ),
    ReportFigure(
        "stability_chart",
        "Added: (c_r, τ) stability chart, Table 2 car; left the whole delay range of the paper, "
        "right a zoom on the critical delay; markers: the paper's operating points.",
    ),
    ReportFigure(
        "frequency_response_cr800",
        "Added: exact frequency response (no Padé), road displacement to the three outputs, "
        "c_r = 800 N·s/m; the ripples every 1/τ Hz are the delayed force's phase winding.",
    ),
    ReportFigure(
        "frequency_response_cr1300",
        "Added: exact frequency response, c_r = 1300 N·s/m; dotted: unstable (not a steady "
        "state); dashed: crossing frequencies.",
    ),
]


def _operating_points(ax, study: PaperStudy, tau_max: float) -> None:
    first = {True: True, False: True}
    for cr, tau in study.cases:
        if tau > tau_max:
            continue
        ok = study.stability[cr].is_stable_at(tau)
        ax.plot(
            cr,
            tau,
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


def _inner_slices(spec: Spectrogram, n_samples: int, fs: float) -> Spectrogram:
    """Only the slices whose window lies inside the record (no edge artefact at the cut)."""
    half = 0.5 * spec.segment_length / fs
    keep = (spec.times >= half - 1e-12) & (spec.times <= n_samples / fs - half + 1e-12)
    return replace(spec, times=spec.times[keep], energy=spec.energy[:, keep])


def _chart_figure(study: PaperStudy):
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.2), constrained_layout=True)
    for ax, key in zip(axes, ("wide", "zoom"), strict=True):
        chart = study.charts[key]
        plot_stability_chart(chart, ax=ax)
        _operating_points(ax, study, chart.y.stop)
        ax.legend(loc="upper right", fontsize=7, framealpha=0.9)
        ax.set_title(
            f"τ up to {chart.y.stop:g} s: roots with Re s > 0 (white = stable)", fontsize=9
        )
    return fig


def _draw(fig_def: ReportFigure, study: PaperStudy):
    name = fig_def.name
    if name.startswith("fig3"):
        results = [study.simulations[(CR_STABLE, t)] for t in TABLE3_DELAYS]
        fig, axes = plot_time_series(results, title="c_r = 800 N·s/m over the bump, 10 km/h")
        for ax in axes:
            ax.set_xlim(0, 6)
        return fig
    if name.startswith("fig4"):
        results = [study.simulations[(CR_UNSTABLE, t)] for t in TABLE4_DELAYS]
        fig, _ = plot_time_series(results, title="c_r = 1300 N·s/m over the bump, 10 km/h")
        return fig
    if "_spectrogram_" in name:
        signal = name.split("_spectrogram_", 1)[1]
        grid = {}
        for t in TABLE4_DELAYS:
            r = study.simulations[(CR_UNSTABLE, t)]
            grid[(signal, t)] = _inner_slices(study.spectrograms[(signal, t)], r.t.size, 1 / r.dt)
        fig, _ = plot_spectrograms(grid, crossings_hz=study.crossings_hz, fmax=100.0)
        return fig
    if name == "band_power_body_acceleration":
        fig, _ = plot_band_power(
            {t: study.band_powers[("body_acceleration", t)] for t in TABLE4_DELAYS},
            signal="body_acceleration",
        )
        return fig
    if name == "root_locus_cr1300":
        fig, ax = plot_spectral_abscissa(study.locus, study.stability[CR_UNSTABLE])
        ax.set_ylim(-4, 4)
        return fig
    if name == "stability_chart":
        return _chart_figure(study)
    if name.startswith("frequency_response_cr"):
        cr = float(name.rsplit("cr", 1)[1])
        crossings = study.crossings_hz if cr == CR_UNSTABLE else ()
        fig, _ = plot_frequency_response(study.responses[cr], crossings_hz=crossings)
        fig.suptitle(f"exact frequency response, c_r = {cr:g} N·s/m", fontsize=10)
        return fig
    raise ValueError(f"unknown report figure {name!r}")  # pragma: no cover


def save_report_figures(
    study: PaperStudy, out_dir: str | Path, *, on_step: Callable[[str], None] | None = None
) -> list[ReportFigure]:
    """Draw every figure of :data:`REPORT_FIGURES` into ``out_dir`` as PNG.

    Parameters
    ----------
    study : PaperStudy
    out_dir : str or Path
        Existing directory.
    on_step : callable, optional
        Called with the file name after each figure.

    Returns
    -------
    list of ReportFigure
    """
    out_dir = Path(out_dir)
    for fig_def in REPORT_FIGURES:
        fig = _draw(fig_def, study)
        try:
            fig.savefig(out_dir / fig_def.file, dpi=DPI)
        finally:
            plt.close(fig)
        if on_step is not None:
            on_step(fig_def.file)
    return list(REPORT_FIGURES)
