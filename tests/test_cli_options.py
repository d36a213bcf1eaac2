"""The shared option builders (cli/options.py) and the CLI's translation of library errors."""

from __future__ import annotations

import argparse
import json

import pytest

from delaysusp.cli import build_parser, main
from delaysusp.cli.common import with_flags
from delaysusp.cli.options import parse_frequencies, parse_taus

#: Commands built from add_road_options: each must offer every road flag.
ROAD_COMMANDS = ("simulate", "timefreq", "control", "sweep", "design")


def _flags(command: str) -> set[str]:
    _, sub = build_parser(command)
    return {s for a in sub[command]._actions for s in a.option_strings}  # noqa: SLF001


def test_every_road_command_has_the_same_road_flags():
    road = {"--road", "--speed", "--bump-height", "--iso-class", "--seed", "--profile"}
    for command in ROAD_COMMANDS:
        assert road <= _flags(command), command


@pytest.mark.parametrize("command", ["stability", "roots", "chart", "response", *ROAD_COMMANDS])
def test_every_command_has_the_model_flags(command):
    assert {"--sprung-mass", "--cr", "--base-damping", "--config", "--json"} <= _flags(command)


def test_tau_lists_from_flags_and_config_values():
    assert parse_taus("0.024, 0.025,") == [0.024, 0.025]
    assert parse_taus(0.02) == [0.02] and parse_taus([0, 0.1]) == [0.0, 0.1]
    for bad in ("", "-0.1", "0.1,x", True):
        with pytest.raises(argparse.ArgumentTypeError):
            parse_taus(bad)
    assert parse_frequencies("1,5") == [1.0, 5.0]
    with pytest.raises(argparse.ArgumentTypeError, match="no frequency"):
        parse_frequencies(",")


def test_a_config_file_gives_a_tau_list(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[model]\ncr = 1300\n\n[simulate]\ntau = [0.024, 0.026]\nduration = 1\n")
    assert main(["simulate", "--config", str(cfg), "--json", "--quiet"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [r["tau_s"] for r in data["runs"]] == [0.024, 0.026]
    assert data["model"]["adjustable_damping"] == 1300


def test_parameter_names_become_flags_but_not_inside_words():
    exc = ValueError("band too high; raise sample_rate (wheel-hop; hop = segment_length/4; --dt)")
    flags = {"sample_rate": "--sample-rate", "hop": "--hop", "segment_length": "--segment-length"}
    assert str(with_flags(exc, {**flags, "dt": "--dt"})) == (
        "band too high; raise --sample-rate (wheel-hop; --hop = --segment-length/4; --dt)"
    )


def test_the_library_names_the_parameter_and_the_cli_the_flag(capsys):
    from delaysusp.model.quarter_car import PAPER_TABLE2
    from delaysusp.model.roads import SpeedBump
    from delaysusp.studies.timefreq import time_frequency_study

    with pytest.raises(ValueError, match="raise sample_rate$") as info:
        time_frequency_study(PAPER_TABLE2, [0.0], SpeedBump(), 1.0, bands=[(0.0, 150.0)])
    assert "--" not in str(info.value)
    assert main(["timefreq", "--duration", "1", "--quiet", "--bands", "0:150"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.rstrip().endswith("raise --sample-rate")


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--duration", "0.5", "--out", "{blocked}/s.csv"],
        ["simulate", "--duration", "0.5", "--plot", "{tmp}/s.nosuchformat"],
        ["roots", "--out", "{blocked}/r.png"],
        ["response", "--freq", "1", "--plot", "{blocked}/b.png"],
    ],
)
def test_an_unwritable_output_is_one_line_exit_2(tmp_path, capsys, argv):
    """CSV (common.write_text) and figures (common.write_figure), as every command writes them."""
    blocked = tmp_path / "a-file"
    blocked.write_text("not a directory\n")
    argv = [a.format(blocked=blocked, tmp=tmp_path) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot write" in err
