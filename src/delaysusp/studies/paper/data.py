"""What Wang, Luo & Zhang (2023) [1]_ print, as printed, and the cases of their section 4.

Strings keep the printed digits (the digit-group spaces of the paper removed:
``"0.755 4"`` is ``"0.7554"``), so the comparison knows each number's
rounding (:func:`half_ulp`).

References
----------
.. [1] Wang C., Luo X., Zhang Y. "Time-Frequency Stability Analysis of
   Semi-Active Suspension System". Automotive Engineer 2023(8): 21-29.
   DOI 10.20104/j.cnki.1674-6546.20230269
"""

from __future__ import annotations

from dataclasses import dataclass
from decimal import Decimal

__all__ = [
    "PAPER_REFERENCE",
    "CR_STABLE",
    "CR_UNSTABLE",
    "TABLE3_DELAYS",
    "TABLE4_DELAYS",
    "PAPER_CROSSING_OMEGA",
    "PAPER_COS_THETA",
    "PAPER_SIN_THETA_SIGN",
    "PAPER_CRITICAL_DELAY",
    "PAPER_TABLE3",
    "PAPER_TABLE4",
    "PAPER_TABLE4_GROWTH",
    "PAPER_PRINTED",
    "PAPER_SPECTROGRAM_FIGURE",
    "PrintedRmsTable",
    "TABLE3",
    "TABLE4",
    "printed_value",
    "half_ulp",
]

#: The paper, in one line (results.json names it).
PAPER_REFERENCE = "Wang, Luo & Zhang 2023, Automotive Engineer 2023(8): 21-29"

#: Adjustable dampings of section 4 [N*s/m]: delay-independent case and unstable case.
CR_STABLE, CR_UNSTABLE = 800.0, 1300.0
#: Delays [s] of Table 3 (c_r = 800 N*s/m) and Table 4 (c_r = 1300 N*s/m).
TABLE3_DELAYS = (0.0, 0.4, 0.8, 1.2)
TABLE4_DELAYS = (0.024, 0.025, 0.026)

#: Crossing frequencies [rad/s], section 4 text before eq. (35); the paper numbers them ascending.
PAPER_CROSSING_OMEGA = ("7.4156", "9.3384", "74.1631", "95.38042")
#: ``cos theta_i`` printed in eq. (35)-(38), the same at all four crossings.
PAPER_COS_THETA = "-0.7192"
#: Sign of ``sin theta_i`` in eq. (35)-(38), in the order of :data:`PAPER_CROSSING_OMEGA`.
PAPER_SIN_THETA_SIGN = (-1, +1, -1, +1)
#: Critical delay [s], section 4 after eq. (38) and conclusion a; stability interval 0-0.025 s.
PAPER_CRITICAL_DELAY = "0.025"
#: Table 3: RMS body acceleration [m/s^2], suspension travel [m], dynamic tire load [N].
PAPER_TABLE3 = {
    0.0: ("0.7554", "0.0036", "381.3165"),
    0.4: ("0.7260", "0.0061", "588.0177"),
    0.8: ("0.6731", "0.0046", "587.2757"),
    1.2: ("0.6896", "0.0053", "587.3433"),
}
#: Table 4: RMS as in Table 3, c_r = 1300 N*s/m.
PAPER_TABLE4 = {
    0.024: ("1.0021", "0.0038", "503.2406"),
    0.025: ("1.3084", "0.0047", "841.0821"),
    0.026: ("9.3393", "0.0317", "7747.000"),
}
#: Table 4 growth rows ("增幅/%") [%] relative to tau = 0.024 s.
PAPER_TABLE4_GROWTH = {
    0.025: ("30.57", "23.68", "67.13"),
    0.026: ("831.97", "734.21", "1439.42"),
}
#: Every printed number, by where it is printed.
PAPER_PRINTED = {
    "crossing_omega_rad_s": PAPER_CROSSING_OMEGA,
    "cos_theta": PAPER_COS_THETA,
    "sin_theta_sign": PAPER_SIN_THETA_SIGN,
    "critical_delay_s": PAPER_CRITICAL_DELAY,
    "stable_delay_interval_s": ("0", PAPER_CRITICAL_DELAY),
    "table3_rms": PAPER_TABLE3,
    "table4_rms": PAPER_TABLE4,
    "table4_growth_percent": PAPER_TABLE4_GROWTH,
}
#: Paper figure of each output's spectrogram (Figs. 5-7), by output name.
PAPER_SPECTROGRAM_FIGURE = {"body_acceleration": 5, "suspension_travel": 6, "tire_load": 7}


@dataclass(frozen=True)
class PrintedRmsTable:
    """Table 3 or 4 of the paper: RMS over the bump per delay, as printed.

    Attributes
    ----------
    number : int
        3 or 4.
    cr : float
        Adjustable damping of the table [N*s/m].
    cells : dict of float to tuple of str
        Delay [s] -> printed RMS of the three outputs, in the order of
        :data:`~delaysusp.model.outputs.OUTPUTS`.
    growth : dict of float to tuple of str
        Printed growth rows [%] relative to the first delay (Table 4 only).
    """

    number: int
    cr: float
    cells: dict[float, tuple[str, str, str]]
    growth: dict[float, tuple[str, str, str]] | None = None

    @property
    def delays(self) -> tuple[float, ...]:
        """Delays of the table's columns [s]."""
        return tuple(self.cells)


TABLE3 = PrintedRmsTable(3, CR_STABLE, PAPER_TABLE3)
TABLE4 = PrintedRmsTable(4, CR_UNSTABLE, PAPER_TABLE4, PAPER_TABLE4_GROWTH)


def printed_value(text: str) -> float:
    """The number a printed string stands for."""
    return float(text)


def half_ulp(text: str) -> float:
    """Half a unit in the last printed digit of ``text`` (the rounding of a printed number)."""
    exp = Decimal(text).as_tuple().exponent
    return 0.5 * 10.0 ** int(exp)
