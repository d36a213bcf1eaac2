"""Issue 10, "Behaviour kept": the CLI prints what it printed before the redesign.

The recorded outputs in ``tests/data/cli_golden/`` were produced by the code as
it stood before the redesign (``python -m tests._golden``). Every number must
stay equal to 1e-6 relative; every other character must stay identical.
Wall-clock timings are the only values left out.
"""

from __future__ import annotations

import json
import math
import re

import pytest

from ._golden import CASES, GOLDEN_DIR, last_digit_unit, run_cli, split_numbers

RTOL = 1e-6
#: Numbers below this are round-off (polish residuals ~1e-18): compared absolutely.
ATOL = 1e-12
#: Wall-clock timings, not results: left out of the comparison.
TIMING_LINE = re.compile(r"; [\d.]+ s$")
TIMING_KEYS = {"seconds"}


def _close(new: float, old: float, extra: float = 0.0) -> bool:
    return abs(new - old) <= RTOL * abs(old) + ATOL + extra


def _compare_json(new, old, path="$"):
    if isinstance(old, dict):
        assert isinstance(new, dict) and set(new) == set(old), f"{path}: keys differ"
        for key in old:
            if key not in TIMING_KEYS:
                _compare_json(new[key], old[key], f"{path}.{key}")
    elif isinstance(old, list):
        assert isinstance(new, list) and len(new) == len(old), f"{path}: lengths differ"
        for i, (a, b) in enumerate(zip(new, old, strict=True)):
            _compare_json(a, b, f"{path}[{i}]")
    elif isinstance(old, bool) or old is None or isinstance(old, str):
        assert new == old, f"{path}: {new!r} != {old!r}"
    else:
        assert isinstance(new, int | float) and not isinstance(new, bool), path
        if math.isnan(old):
            assert math.isnan(new), path
        else:
            assert _close(new, old), f"{path}: {new!r} != recorded {old!r}"


@pytest.mark.parametrize("name", sorted(CASES))
def test_text_output_is_unchanged(name):
    old = (GOLDEN_DIR / f"{name}.txt").read_text().splitlines()
    new = run_cli(CASES[name]).splitlines()
    assert len(new) == len(old), f"{name}: {len(new)} lines, recorded {len(old)}"
    for line_new, line_old in zip(new, old, strict=True):
        if TIMING_LINE.search(line_old):
            line_new, line_old = TIMING_LINE.sub("", line_new), TIMING_LINE.sub("", line_old)
        skel_new, nums_new = split_numbers(line_new)
        skel_old, nums_old = split_numbers(line_old)
        assert skel_new == skel_old, f"{name}: {line_new!r} != recorded {line_old!r}"
        for a, b in zip(nums_new, nums_old, strict=True):
            assert _close(float(a), float(b), last_digit_unit(b)), (
                f"{name}: {a} != recorded {b} in {line_old!r}"
            )


@pytest.mark.parametrize("name", sorted(CASES))
def test_json_output_is_unchanged(name):
    old = json.loads((GOLDEN_DIR / f"{name}.json").read_text())
    new = json.loads(run_cli([*CASES[name], "--json"]))
    _compare_json(new, old)


def test_the_comparison_can_fail():
    """A changed digit beyond the tolerance or a changed word is caught."""
    with pytest.raises(AssertionError):
        _compare_json({"a": [1.0, 2.0]}, {"a": [1.0, 2.00001]})
    with pytest.raises(AssertionError):
        _compare_json({"a": "stable"}, {"a": "unstable"})
    skel, nums = split_numbers("tau = 0.025670 s")
    assert skel == ["tau = ", " s"] and nums == ["0.025670"]
    assert last_digit_unit("0.025670") == pytest.approx(1e-6)
    assert last_digit_unit("1.70e-18") == pytest.approx(1e-20)
    assert not _close(0.025672, 0.025670, last_digit_unit("0.025670"))
