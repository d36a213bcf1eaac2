"""Figures of characteristic roots and of the root locus in the delay."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..analysis.locus import RootLocus
from ..analysis.roots import CharacteristicRoots
from ..analysis.stability import StabilityAnalysis

__all__ = ["plot_roots", "plot_spectral_abscissa"]


def plot_roots(result: CharacteristicRoots, ax=None):
    """Roots (and their conjugates) in the complex plane.

    Returns
    -------
    fig, ax
    """
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(6, 5))
    r = result.roots
    unstable = r.real > 0
    for part, color, label in (
        (~unstable, "tab:blue", "Re s < 0"),
        (unstable, "tab:red", "Re s > 0"),
    ):
        if np.any(part):
            ax.plot(r[part].real, r[part].imag, "o", color=color, label=label)
            ax.plot(r[part].real, -r[part].imag, "o", color=color, mfc="none")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("Re s [1/s]")
    ax.set_ylabel("Im s [rad/s]")
    ax.set_title(f"rightmost characteristic roots, tau = {result.tau:g} s")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    return fig, ax


def plot_spectral_abscissa(locus: RootLocus, analysis: StabilityAnalysis | None = None, ax=None):
    """Spectral abscissa vs tau with the analytic crossing delays (eq. 24) marked.

    Returns
    -------
    fig, ax
    """
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(8, 4.5))
    ax.plot(locus.taus, locus.spectral_abscissa, "k-", lw=1.5, label="spectral abscissa (spectral)")
    ax.axhline(0.0, color="k", lw=0.8)
    if analysis is not None:
        lo, hi = float(locus.taus.min()), float(locus.taus.max())
        first = {1: True, -1: True, 0: True}
        for sw in analysis.switches:
            if lo <= sw.tau <= hi:
                color = {1: "tab:red", -1: "tab:blue"}.get(sw.direction, "tab:gray")
                name = {1: "destabilising crossing", -1: "stabilising crossing"}.get(
                    sw.direction, "touching"
                )
                ax.axvline(
                    sw.tau,
                    color=color,
                    ls="--",
                    lw=0.9,
                    label=name if first[sw.direction] else None,
                )
                first[sw.direction] = False
        for a, b in analysis.stable_delay_intervals:
            ax.axvspan(max(a, lo), min(b, hi), color="tab:green", alpha=0.12, lw=0)
    ax.set_xlabel("delay tau [s]")
    ax.set_ylabel("max Re s [1/s]")
    ax.set_title("spectral abscissa vs delay; dashed: analytic crossing delays, green: stable")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return fig, ax
