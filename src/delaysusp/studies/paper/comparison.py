"""Every number the paper prints beside ours, with the reason for a difference and our check.

:func:`compare_with_paper` gives one :class:`ComparisonRow` per printed
number (:data:`~.data.PAPER_PRINTED`): the relative difference, whether it
agrees within the printed rounding, why it differs and how our value is
checked by an independent method. :func:`paper_claims` checks the findings
the paper states in words.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...model.outputs import OUTPUTS
from .data import (
    PAPER_COS_THETA,
    PAPER_CRITICAL_DELAY,
    PAPER_CROSSING_OMEGA,
    PAPER_SIN_THETA_SIGN,
    TABLE3,
    TABLE4,
    PrintedRmsTable,
    half_ulp,
    printed_value,
)
from .results import DampingCase, PaperStudy

__all__ = ["ComparisonRow", "Claim", "compare_with_paper", "rms_cell_rows", "paper_claims"]


@dataclass(frozen=True)
class ComparisonRow:
    """One printed number of the paper beside ours.

    Attributes
    ----------
    quantity : str
        What it is and where it is printed.
    unit : str
    paper, ours : float or str
        Paper's value as printed (str) and ours (float, or text for signs and intervals).
    rel_diff : float or None
        ``(ours - paper) / |paper|`` [-], ``None`` when not numeric.
    status : str
        ``"agrees"`` (within the printed rounding), ``"close"`` (< 3 %), ``"differs"``.
    reason : str
        One line: why they differ (or ``""`` when they agree).
    proof : str
        How our value is checked independently.
    """

    quantity: str
    unit: str
    paper: str
    ours: float | str
    rel_diff: float | None
    status: str
    reason: str
    proof: str

    def to_dict(self) -> dict:
        return {
            "quantity": self.quantity,
            "unit": self.unit,
            "paper": self.paper,
            "ours": self.ours,
            "rel_diff": self.rel_diff,
            "status": self.status,
            "reason": self.reason,
            "proof": self.proof,
        }


@dataclass(frozen=True)
class Claim:
    """A finding the paper states in words, and what our numbers say."""

    where: str
    paper: str
    ours: str
    holds: bool

    def to_dict(self) -> dict:
        return {"where": self.where, "paper": self.paper, "ours": self.ours, "holds": self.holds}


# ---------------------------------------------------------------------------
# Paper vs computed
# ---------------------------------------------------------------------------

_FIT = (
    "unstated parameters: bump h, L and RMS window not printed "
    "(fitted: 0.0457 m, 0.3 m, 10 s; one scale h for all 21 cells)"
)
_SIM_PROOF = "RK4 delay integrator vs independent solve_ivp method of steps (tests)"


def _row(quantity, unit, paper: str, ours: float, reason_if_differs: str, proof: str):
    p = printed_value(paper)
    rel = (ours - p) / abs(p) if p != 0 else None
    if abs(ours - p) <= half_ulp(paper) * (1 + 1e-9):
        status, reason = "agrees", "rounding only: ours rounds to the printed value"
    elif rel is not None and abs(rel) < 0.03:
        status, reason = "close", reason_if_differs
    else:
        status, reason = "differs", reason_if_differs
    return ComparisonRow(quantity, unit, paper, ours, rel, status, reason, proof)


def _by_omega(study: PaperStudy):
    """Crossings of ``c_r = 1300`` ascending in omega, as the paper numbers them."""
    return sorted(study.cr_unstable.stability.crossings, key=lambda c: c.omega)


def _crossing_rows(study: PaperStudy) -> list[ComparisonRow]:
    rows = []
    checks = {c.omega: c for c in study.cr_unstable.crossing_checks}
    for i, (text, c) in enumerate(
        zip(PAPER_CROSSING_OMEGA, _by_omega(study), strict=True), start=1
    ):
        chk = checks.get(c.omega)
        proof = "positive root of F(ω) = |P(iω)|² − |Q(iω)|² (eq. 22) by exact real-root isolation"
        if chk is not None:
            proof += (
                f"; spectral method at τ = {chk.tau:.6f} s finds the root "
                f"{chk.root.real:+.1e} + {chk.root.imag:.4f}i"
            )
        rows.append(
            _row(
                f"crossing frequency ω{i} (section 4, c_r = 1300)",
                "rad/s",
                text,
                c.omega,
                "rounding in the paper's root solver (last two printed digits; docs/paper-notes.md)",
                proof,
            )
        )
    return rows


def _phase_rows(study: PaperStudy) -> list[ComparisonRow]:
    """``cos theta_i`` and the sign of ``sin theta_i`` of eq. (35)-(38)."""
    by_omega = _by_omega(study)
    rows = [
        _row(
            f"cos θ{i} (eq. {34 + i}, ω{i} = {c.omega:.4f} rad/s)",
            "-",
            PAPER_COS_THETA,
            c.cos_theta,
            "misprint: −0.7192 for −0.7692 = −c2/c_r (eq. 23 with Q_R = 0; docs/paper-notes.md)",
            "closed form cos θ = −c2/c_r = −1000/1300 equals eq. (23) evaluated from P, Q",
        )
        for i, c in enumerate(by_omega, start=1)
    ]
    for i, (sign, c) in enumerate(zip(PAPER_SIN_THETA_SIGN, by_omega, strict=True), start=1):
        ours_sign = 1 if c.sin_theta > 0 else -1
        rows.append(
            ComparisonRow(
                f"sign of sin θ{i} (eq. {34 + i})",
                "-",
                "> 0" if sign > 0 else "< 0",
                f"{c.sin_theta:+.4f}",
                None,
                "agrees" if ours_sign == sign else "differs",
                "" if ours_sign == sign else "sign differs",
                "eq. (23); θ = atan2(sin θ, cos θ) in [0, 2π)",
            )
        )
    return rows


def _delay_rows(study: PaperStudy) -> list[ComparisonRow]:
    """Critical delay, stable delay interval and the delay-independent ``c_r`` range."""
    cc = study.critical_check
    tc = study.critical_delay
    crit_proof = f"spectral root count {cc.before} at τ* − 0.1 ms and {cc.after} at τ* + 0.1 ms"
    sc = study.locus.sign_changes()
    if sc.size:
        crit_proof += f"; root locus abscissa changes sign at {sc[0]:.5f} s"
    rounding = (
        "rounding: the paper gives τ* to 1 ms (0.025 s stable, 0.026 s unstable, as here); "
        "0.025 s is 0.67 ms below the true τ*"
    )
    a = study.cr_unstable.stability
    windows = a.stable_delay_intervals
    later = " ∪ ".join(f"({lo:.6f}, {hi:.6f})" for lo, hi in windows[1:])
    di = a.delay_independent_gain
    return [
        _row(
            "critical delay τ* (section 4, conclusion a)",
            "s",
            PAPER_CRITICAL_DELAY,
            tc,
            rounding,
            crit_proof,
        ),
        ComparisonRow(
            "stable delay interval (section 4)",
            "s",
            "0 – 0.025",
            f"[0, {tc:.6f})" + (f" ∪ {later}" if later else ""),
            (tc - 0.025) / 0.025,
            "differs",
            "rounding of τ*; the paper stops at the first switch and misses "
            f"{len(windows) - 1} later stable windows",
            "every segment between switches up to 0.3 s re-counted by the spectral method "
            "(table of stable windows)",
        ),
        ComparisonRow(
            "c_r stable for every delay (section 3.1)",
            "N·s/m",
            "not printed (conditions only)",
            " ∪ ".join(str(iv) for iv in di) if di else "none",
            None,
            "not printed",
            "the paper gives the conditions a, b but no interval; ours is exact: 0 ≤ c_r < c2",
            "stationary points of |P|²/|Q|², checked against the closed form c_r < c2 "
            "(docs/paper-notes.md)",
        ),
    ]


def rms_cell_rows(table: PrintedRmsTable, damping: DampingCase) -> list[ComparisonRow]:
    """The RMS cells of Table 3 or 4 (``damping``: the study's case of the table's ``c_r``)."""
    rows = []
    for tau, printed in table.cells.items():
        case = damping.case(tau)
        for q, text in zip(OUTPUTS, printed, strict=True):
            reason = _FIT
            if q.name == "suspension_travel":
                reason += "; the paper rounds travel to 0.1 mm"
            if not case.stable:
                reason = "unstable: RMS grows with the window length; " + _FIT
            rows.append(
                _row(
                    f"Table {table.number}, τ = {tau:g} s, RMS {q.title}",
                    q.pretty_unit,
                    text,
                    case.simulation.rms[q.name],
                    reason,
                    _SIM_PROOF,
                )
            )
    return rows


def _growth_rows(table: PrintedRmsTable, damping: DampingCase) -> list[ComparisonRow]:
    """The growth rows of Table 4 (relative to its first delay)."""
    first = table.delays[0]
    return [
        _row(
            f"Table {table.number} growth, τ = {tau:g} s vs {first:g} s, {q.title}",
            "%",
            text,
            damping.rms_growth(tau, q.name),
            "a ratio of RMS values: independent of h; depends on the unstated L "
            "and window, and amplifies the cells' differences",
            "ratio of the RMS values above",
        )
        for tau, printed in (table.growth or {}).items()
        for q, text in zip(OUTPUTS, printed, strict=True)
    ]


def compare_with_paper(study: PaperStudy) -> list[ComparisonRow]:
    """Every number the paper prints beside ours (:data:`~.data.PAPER_PRINTED`)."""
    return [
        *_crossing_rows(study),
        *_phase_rows(study),
        *_delay_rows(study),
        *rms_cell_rows(TABLE3, study.cr_stable),
        *rms_cell_rows(TABLE4, study.cr_unstable),
        *_growth_rows(TABLE4, study.cr_unstable),
    ]


# ---------------------------------------------------------------------------
# The paper's findings in words
# ---------------------------------------------------------------------------


def _table3_claims(study: PaperStudy) -> list[Claim]:
    s800 = study.cr_stable.stability
    di = s800.delay_independent_gain or []
    claims = [
        Claim(
            "section 4",
            "c_r = 800 N·s/m lies in the delay-stable range: stable at 0, 0.4, 0.8, 1.2 s",
            f"c_r stable for every delay: {' ∪ '.join(map(str, di))} N·s/m; "
            f"800 is {'inside' if s800.delay_independent else 'outside'}",
            s800.delay_independent,
        )
    ]
    delays = study.cr_stable.delays
    sims3 = [c.simulation for c in study.cr_stable.cases]
    acc = [r.rms["body_acceleration"] for r in sims3]
    best = delays[int(np.argmin(acc))]
    claims.append(
        Claim(
            "Table 3",
            "body acceleration RMS is smallest at τ = 0.8 s",
            f"smallest at τ = {best:g} s ({min(acc):.4f} m/s²)",
            best == 0.8,
        )
    )
    for q in OUTPUTS[1:]:  # suspension travel, tire load
        b = delays[int(np.argmin([r.rms[q.name] for r in sims3]))]
        claims.append(
            Claim(
                "Table 3",
                f"{q.title} RMS is smallest at τ = 0 s",
                f"smallest at τ = {b:g} s",
                b == 0.0,
            )
        )
    peaks = [r.peak["body_acceleration"] for r in sims3]
    claims.append(
        Claim(
            "Fig. 3",
            "τ = 0 s has the worst first peak of body acceleration",
            "peak |body acceleration|: "
            + ", ".join(f"{p:.3f}" for p in peaks)
            + " m/s² at τ = 0, 0.4, 0.8, 1.2 s",
            int(np.argmax(peaks)) == 0,
        )
    )
    return claims


def _table4_claims(study: PaperStudy) -> list[Claim]:
    d = study.cr_unstable
    ab = {c.tau: c.rightmost.spectral_abscissa for c in d.cases}
    g = {t: d.rms_growth(t, "body_acceleration") for t in d.delays[1:]}
    return [
        Claim(
            "Fig. 4",
            "τ = 0.024 and 0.025 s converge, 0.024 s faster; 0.026 s diverges",
            "rightmost root real part: "
            + ", ".join(f"{ab[t]:+.3f} 1/s at {t:g} s" for t in d.delays),
            ab[0.024] < ab[0.025] < 0 < ab[0.026],
        ),
        Claim(
            "Table 4",
            "RMS grows at 0.025 s but not by multiples; by multiples at 0.026 s",
            f"body acceleration +{g[0.025]:.1f} % at 0.025 s, +{g[0.026]:.0f} % at 0.026 s",
            g[0.025] < 100 < g[0.026],
        ),
    ]


def _spectra_claims(study: PaperStudy) -> list[Claim]:
    delays = study.cr_unstable.delays
    low = [float(s.band_power.share[0]) for s in study.spectra]
    lowest = {
        q.name: min(float(s.band_power.share[0]) for s in study.spectra_of(q.name)) for q in OUTPUTS
    }
    other = {
        s.tau: float(np.sum(s.band_power.energy[1:])) for s in study.spectra_of("body_acceleration")
    }
    return [
        Claim(
            "Figs. 5-7",
            "0-20 Hz power is clearly larger than the other bands",
            "0-20 Hz share of energy: "
            + ", ".join(f"{100 * lowest[q.name]:.2f} %" for q in OUTPUTS)
            + " (smallest over the three delays; body acceleration, travel, tire load)",
            all(v > 0.5 for v in low),
        ),
        Claim(
            "Figs. 5-7",
            "with growing delay the power of the other bands increases",
            "body acceleration energy above 20 Hz: "
            + ", ".join(f"{other[t]:.3g}" for t in delays)
            + " (m/s²)²·s at 0.024, 0.025, 0.026 s",
            other[0.024] < other[0.025] < other[0.026],
        ),
    ]


def paper_claims(study: PaperStudy) -> list[Claim]:
    """The paper's findings in words (section 4, conclusions), checked against our numbers."""
    return [*_table3_claims(study), *_table4_claims(study), *_spectra_claims(study)]
