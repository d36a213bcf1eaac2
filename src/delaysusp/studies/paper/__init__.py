"""The paper's whole study, recomputed, with every printed number beside ours.

Wang, Luo & Zhang (2023) [1]_, section 4, with the Table 2 car:

* :mod:`.data`: what the paper prints, as printed, and its cases;
* :mod:`.study`: :func:`run_study`, the computation;
* :mod:`.results`: the :class:`PaperStudy` it returns and the cases it holds;
* :mod:`.checks`: the spectral checks of the exact stability analysis;
* :mod:`.comparison`: :func:`compare_with_paper` (every printed number beside
  ours, with the reason for a difference) and :func:`paper_claims`.

The core never imports matplotlib: figures, tables and the written report
are :mod:`delaysusp.report`.

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
   DOI 10.20104/j.cnki.1674-6546.20230269
"""

from .checks import CriticalCheck, CrossingCheck, SegmentCheck
from .comparison import Claim, ComparisonRow, compare_with_paper, paper_claims
from .data import (
    CR_STABLE,
    CR_UNSTABLE,
    PAPER_COS_THETA,
    PAPER_CRITICAL_DELAY,
    PAPER_CROSSING_OMEGA,
    PAPER_PRINTED,
    PAPER_SIN_THETA_SIGN,
    PAPER_TABLE3,
    PAPER_TABLE4,
    PAPER_TABLE4_GROWTH,
    TABLE3_DELAYS,
    TABLE4_DELAYS,
)
from .results import BumpCase, Comfort, DampingCase, PaperStudy, SignalSpectrum

_LAZY = {"STUDY_STEPS", "run_study"}  # the computation: imported when first used


def __getattr__(name: str):
    # the result types and the comparison load without the whole computation (a helper
    # process that only draws figures from a study needs no simulator, chart or solver)
    if name in _LAZY:
        from . import study

        return getattr(study, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "PAPER_PRINTED",
    "PAPER_CROSSING_OMEGA",
    "PAPER_COS_THETA",
    "PAPER_SIN_THETA_SIGN",
    "PAPER_CRITICAL_DELAY",
    "PAPER_TABLE3",
    "PAPER_TABLE4",
    "PAPER_TABLE4_GROWTH",
    "TABLE3_DELAYS",
    "TABLE4_DELAYS",
    "CR_STABLE",
    "CR_UNSTABLE",
    "STUDY_STEPS",
    "SegmentCheck",
    "CrossingCheck",
    "CriticalCheck",
    "Comfort",
    "BumpCase",
    "DampingCase",
    "SignalSpectrum",
    "PaperStudy",
    "run_study",
    "ComparisonRow",
    "Claim",
    "compare_with_paper",
    "paper_claims",
]
