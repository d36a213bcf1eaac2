"""Pieces every subcommand shares: model options, config files, number parsing, output."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable
from typing import Any

from .._util.jsonclean import clean_json
from ..model.quarter_car import PAPER_TABLE2, QuarterCar
from .config import MODEL_KEYS, ConfigError, load_config

__all__ = [
    "CliError",
    "Parser",
    "number",
    "add_model_options",
    "add_output_options",
    "apply_config",
    "model_from_args",
    "print_json",
]


class CliError(Exception):
    """Bad input: printed as one line, exit status 2."""

    def __init__(self, message: str, prog: str = "delaysusp") -> None:
        super().__init__(message)
        self.prog = prog


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit status 2 (no usage dump)."""

    def error(self, message: str):  # type: ignore[override]
        raise CliError(message, prog=self.prog)


def number(
    *,
    minimum: float | None = None,
    exclusive: bool = False,
    unit: str = "",
    integer: bool = False,
) -> Callable[[Any], float]:
    """A converter for a finite number with an optional lower bound, for CLI and config."""
    bound = ""
    if minimum is not None:
        bound = f" {'>' if exclusive else '>='} {minimum:g}"
    kind = "an integer" if integer else "a finite number"
    allowed = f"{kind}{bound}" + (f" [{unit}]" if unit else "")

    def convert(text: Any) -> float:
        if isinstance(text, bool):
            raise argparse.ArgumentTypeError(f"{text!r} is not a number; allowed: {allowed}")
        try:
            value = int(text) if integer and not isinstance(text, float) else float(text)
        except (TypeError, ValueError):
            raise argparse.ArgumentTypeError(
                f"{text!r} is not a number; allowed: {allowed}"
            ) from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not finite; allowed: {allowed}")
        if minimum is not None and (value <= minimum if exclusive else value < minimum):
            raise argparse.ArgumentTypeError(f"{text!r} is out of range; allowed: {allowed}")
        return value

    convert.__name__ = "number"
    return convert


# flag, QuarterCar field, converter, help
_MODEL_OPTIONS = (
    (
        "--sprung-mass",
        "sprung_mass",
        number(minimum=0, exclusive=True, unit="kg"),
        "body mass m2 [kg]",
    ),
    (
        "--unsprung-mass",
        "unsprung_mass",
        number(minimum=0, exclusive=True, unit="kg"),
        "wheel mass m1 [kg]",
    ),
    (
        "--suspension-stiffness",
        "suspension_stiffness",
        number(minimum=0, exclusive=True, unit="N/m"),
        "suspension spring rate k2 [N/m]",
    ),
    (
        "--tire-stiffness",
        "tire_stiffness",
        number(minimum=0, exclusive=True, unit="N/m"),
        "tire stiffness k1 [N/m]",
    ),
    (
        "--base-damping",
        "base_damping",
        number(minimum=0, unit="N*s/m"),
        "instantaneous base damping c2 [N*s/m]",
    ),
    (
        "--cr",
        "adjustable_damping",
        number(minimum=0, unit="N*s/m"),
        "adjustable (delayed) damping c_r [N*s/m]",
    ),
)


def add_model_options(parser: argparse.ArgumentParser) -> None:
    """The quarter-car options shared by every subcommand, plus ``--config``."""
    group = parser.add_argument_group("model (defaults: the paper's Table 2, c_r = 800 N*s/m)")
    for flag, name, convert, text in _MODEL_OPTIONS:
        group.add_argument(
            flag,
            dest=name,
            type=convert,
            default=getattr(PAPER_TABLE2, name),
            help=f"{text} (default: %(default)g)",
        )
    group.add_argument(
        "--config",
        metavar="FILE.toml",
        help="TOML file: [model] and [<command>] tables; flags override it",
    )


def add_output_options(parser: argparse.ArgumentParser, *, progress: bool = False) -> None:
    """``--json`` and (for long jobs) ``--quiet``."""
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    if progress:
        parser.add_argument("--quiet", action="store_true", help="no progress bar on stderr")


def apply_config(parser: argparse.ArgumentParser, argv: list[str], command: str) -> None:
    """Load ``--config`` (if given) and set its values as the parser's defaults.

    ``[model]`` fills the model options, ``[<command>]`` the command's own options
    (keys are option names with ``_`` or ``-``). Values go through the same
    validation as flags.
    """
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--config")
    known, _ = pre.parse_known_args(argv)
    if not known.config:
        return
    try:
        data = load_config(known.config)
    except ConfigError as exc:
        raise CliError(str(exc)) from None
    actions = {a.dest: a for a in parser._actions}  # noqa: SLF001 - argparse has no public map
    defaults: dict[str, Any] = {}
    for section, table in data.items():
        if section not in ("model", command):
            continue
        for key, value in table.items():
            dest = key.replace("-", "_")
            action = actions.get(dest)
            if (
                action is None
                or dest in ("config", "help")
                or (section == "model" and dest not in MODEL_KEYS)
            ):
                raise CliError(f"config [{section}]: unknown key {key!r}")
            if action.type is not None:
                try:
                    value = action.type(value)
                except argparse.ArgumentTypeError as exc:
                    raise CliError(f"config [{section}] {key}: {exc}") from None
            defaults[dest] = value
    parser.set_defaults(**defaults)


def model_from_args(args: argparse.Namespace) -> QuarterCar:
    """Build the quarter car from parsed options."""
    try:
        return QuarterCar(**{name: getattr(args, name) for name in MODEL_KEYS})
    except ValueError as exc:
        raise CliError(str(exc)) from None


def print_json(obj: Any) -> None:
    """Print exactly one JSON object to stdout."""
    json.dump(clean_json(obj), sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")
