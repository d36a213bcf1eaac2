"""Recorded CLI outputs that the redesign (issue 10) must keep to 1e-6 relative.

``python -m tests._golden`` records them into ``tests/data/cli_golden/``; only
do that on purpose, when a printed number is meant to change. The check is
:mod:`tests.test_cli_golden`: every number in the text and JSON output must
equal the recorded one to 1e-6 relative (text also within one unit of its last
printed digit, so a rounding flip at that digit is not a failure), and every
non-numeric character must be identical.
"""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

GOLDEN_DIR = Path(__file__).parent / "data" / "cli_golden"

#: name -> argv of each recorded command (issue 10, "Behaviour kept").
CASES: dict[str, list[str]] = {
    "stability_cr1300": ["stability", "--cr", "1300", "--tau-max", "0.5"],
    "stability_cr2000_heavy": [
        "stability",
        "--cr",
        "2000",
        "--sprung-mass",
        "400",
        "--unsprung-mass",
        "45",
        "--tau-max",
        "0.3",
    ],
    "roots_cr1300": ["roots", "--cr", "1300", "--tau", "0.026", "--count", "5"],
    "simulate_bump": ["simulate", "--cr", "1300", "--tau", "0.024,0.025,0.026", "--duration", "20"],
    "simulate_iso8608": [
        "simulate",
        "--road",
        "iso8608",
        "--cr",
        "800",
        "--tau",
        "0.02",
        "--duration",
        "5",
    ],
    "response": ["response", "--cr", "1300", "--tau", "0.02", "--freq", "1,5,10,15"],
    "timefreq": [
        "timefreq",
        "--cr",
        "1300",
        "--tau",
        "0.024,0.025,0.026",
        "--signal",
        "all",
        "--duration",
        "10",
    ],
    "control": ["control", "--tau", "0.02"],
    "chart": ["chart", "--x", "cr:500:3000:26", "--y", "tau:0:0.3:31"],
}

_NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def run_cli(argv: list[str]) -> str:
    """stdout of one in-process ``delaysusp ARGV``, stderr dropped (asserts exit status 0)."""
    from delaysusp.cli import main

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(io.StringIO()):
        status = main(argv)
    assert status == 0, f"delaysusp {' '.join(argv)} exited {status}"
    return buf.getvalue()


def split_numbers(text: str) -> tuple[list[str], list[str]]:
    """``(skeleton pieces, number strings)`` of a text, numbers cut out."""
    return _NUMBER.split(text), _NUMBER.findall(text)


def last_digit_unit(token: str) -> float:
    """One unit of the last printed digit of a number token (``"0.0257" -> 1e-4``)."""
    mantissa, _, exponent = token.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 10.0 ** (-decimals + (int(exponent) if exponent else 0))


def record() -> None:
    GOLDEN_DIR.mkdir(parents=True, exist_ok=True)
    for name, argv in CASES.items():
        (GOLDEN_DIR / f"{name}.txt").write_text(run_cli(argv))
        (GOLDEN_DIR / f"{name}.json").write_text(run_cli([*argv, "--json"]))
        print("recorded", name)


if __name__ == "__main__":
    record()
