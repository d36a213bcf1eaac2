"""Figures of the control-law analyses: Pareto front with the stability boundary, (gain, tau) charts."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..analysis.law_stability import LawStabilityChart
from ..studies.delay_benefit import DelayStudy
from ..studies.design import DesignResult
from ..studies.pareto import ParetoFront

__all__ = ["plot_pareto", "plot_law_chart", "plot_design"]


def plot_pareto(front: ParetoFront, ax=None, *, design: DesignResult | None = None):
    """Comfort ``a_w`` vs RMS tire-load ratio over the gains; Pareto points, stability boundary.

    Ideal (linear) settings unstable at ``tau`` are grey crosses (clipped to
    the plot when they grow without bound); the gain where the ideal law
    loses stability is marked on its curve.

    Returns
    -------
    fig, ax
    """
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(7, 5))

    def xy(evs):
        return np.array([e.rms_tire_load_ratio for e in evs]), np.array([e.comfort for e in evs])

    finite = [e for e in front.semiactive + front.ideal if e.stable_enough()]
    if front.semiactive:
        x, y = xy(front.semiactive)
        ax.plot(
            x, y, "-o", ms=3, color="tab:blue", label=f"{front.semiactive[0].law.name}, semi-active"
        )
    if front.ideal:
        stable = [e for e in front.ideal if e.stable_enough()]
        unstable = [e for e in front.ideal if not e.stable_enough()]
        if stable:
            x, y = xy(stable)
            ax.plot(x, y, "-s", ms=3, color="tab:orange", label="same law, ideal delayed force")
        if unstable and finite:
            ymax = max(e.comfort for e in finite) * 1.15
            xs = [
                min(e.rms_tire_load_ratio, max(f.rms_tire_load_ratio for f in finite))
                for e in unstable
            ]
            ax.plot(xs, [ymax] * len(xs), "x", color="grey", label="ideal: unstable at this delay")
        for g in front.stability_boundary:
            near = min(front.ideal, key=lambda e: abs(e.law.gain - g))
            ax.plot(near.rms_tire_load_ratio, near.comfort, "D", mfc="none", mec="red", ms=10)
            ax.annotate(
                f"stability boundary\ngain = {g:.0f} N*s/m",
                (near.rms_tire_load_ratio, near.comfort),
                textcoords="offset points",
                xytext=(8, 8),
                fontsize=8,
                color="red",
            )
    if front.front:
        x, y = xy(front.front)
        ax.plot(x, y, "o", mfc="none", mec="k", ms=8, label="Pareto front")
    p = front.paper
    ax.plot(
        p.rms_tire_load_ratio,
        p.comfort,
        "*",
        ms=14,
        color="tab:green",
        label=f"paper: c_r = {p.law.gain:g} N*s/m",
    )
    if design is not None and design.best is not None:
        b = design.best
        ax.plot(
            b.rms_tire_load_ratio, b.comfort, "P", ms=12, color="tab:red", label="design optimum"
        )
    ax.set_xlabel("RMS dynamic tire load / static load [-] (road holding)")
    ax.set_ylabel("W_k weighted RMS body acceleration a_w [m/s^2] (comfort)")
    ax.set_title(f"comfort vs road holding, tau = {front.tau * 1e3:g} ms")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig, ax


def plot_delay_study(study: DelayStudy, ax=None):
    """``a_w`` over the delay, unstable delays shaded."""
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(6, 4))
    ax.plot(study.taus * 1e3, study.comfort, "-o", ms=3)
    if study.stable is not None:
        for t, s in zip(study.taus, study.stable, strict=True):
            if not s:
                ax.axvspan(t * 1e3 - 0.5, t * 1e3 + 0.5, color="red", alpha=0.15, lw=0)
    if np.isfinite(study.best_tau):
        ax.axvline(study.best_tau * 1e3, ls="--", color="k", lw=0.8)
    ax.set_xlabel("delay tau [ms]")
    ax.set_ylabel("a_w [m/s^2]")
    ax.set_title(f"{study.law.formula()}: a_w vs delay (red: unstable)", fontsize=9)
    ax.grid(True, alpha=0.3)
    return fig, ax


def plot_law_chart(chart: LawStabilityChart, ax=None):
    """Right-half-plane root count over (gain, tau); white is stable; delay-independent gains hatched."""
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(7, 5))
    g, t = chart.gains, chart.taus
    mesh = ax.pcolormesh(
        g,
        t * 1e3,
        chart.unstable_roots.T,
        shading="nearest",
        cmap="Reds",
        vmin=0,
        vmax=max(2, int(chart.unstable_roots.max())),
    )
    fig.colorbar(mesh, ax=ax, label="roots with Re s > 0")
    ax.plot(g, chart.critical_delay * 1e3, "k-", lw=1, label="critical delay")
    for iv in chart.delay_independent_gain:
        hi = min(iv.hi, g.max())
        ax.axvspan(
            iv.lo,
            hi,
            fill=False,
            hatch="//",
            ec="tab:green",
            lw=0,
            label=f"stable for every delay: {iv}",
        )
    ax.set_xlabel(f"{chart.law.name} gain [N*s/m]")
    ax.set_ylabel("delay tau [ms]")
    ax.set_title(f"{chart.law.name}, ideal delayed force: exact stability")
    ax.legend(fontsize=8, loc="upper right")
    return fig, ax


def plot_design(
    front: ParetoFront, design: DesignResult | None = None, study: DelayStudy | None = None
):
    """Pareto front (and the delay study beside it): ``(fig, axes)``."""
    ncols = 2 if study is not None else 1
    fig, axes = plt.subplots(1, ncols, figsize=(7 * ncols, 5), squeeze=False)
    plot_pareto(front, axes[0, 0], design=design)
    if study is not None:
        plot_delay_study(study, axes[0, 1])
    fig.tight_layout()
    return fig, axes
