"""Pieces every subcommand shares: errors, number parsing, config files, output, figures.

The option builders themselves are in :mod:`delaysusp.cli.options`.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import re
import sys
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

from .._util.jsonclean import clean_json
from .config import MODEL_KEYS, ConfigError, load_config

__all__ = [
    "CliError",
    "Parser",
    "number",
    "apply_config",
    "print_json",
    "with_flags",
    "write_text",
    "write_figure",
    "figures_to_files",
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


def print_json(obj: Any) -> None:
    """Print exactly one JSON object to stdout."""
    json.dump(clean_json(obj), sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


def with_flags(exc: Exception, flags: Mapping[str, str]) -> CliError:
    """The library's message as a CLI error, its parameter names spelled as flags.

    The library names its parameters (``raise sample_rate``); the user typed
    flags (``--sample-rate``). ``flags`` maps the one to the other, for the
    parameters a command passes on from its flags.
    """
    text = str(exc)
    for name, flag in flags.items():
        text = re.sub(rf"(?<![\w-]){re.escape(name)}(?![\w-])", flag, text)
    return CliError(text)


def write_text(path: str | Path, text: str) -> None:
    """Atomically write an output file; a failure is one line of error (exit 2)."""
    from .._util.fileio import atomic_write_text

    try:
        atomic_write_text(path, text)
    except OSError as exc:
        raise CliError(f"cannot write {path}: {exc.strerror or exc}") from None


#: Figure formats matplotlib writes without extra packages.
FIGURE_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp")


def check_writable(path: str | Path | None, *, figure: bool = False) -> None:
    """Refuse, before any computation, an output that could not be written afterwards.

    The nearest existing folder of ``path`` must be writable (and ``path``
    itself, if it exists); a figure needs a known format suffix.
    """
    if path is None:
        return
    target = Path(path)
    if figure and target.suffix.lower().lstrip(".") not in FIGURE_FORMATS:
        raise CliError(
            f"cannot write figure {path}: the suffix must be one of {', '.join(FIGURE_FORMATS)}"
        )
    if target.is_dir():
        raise CliError(f"cannot write {path}: it is a directory")
    if target.exists() and not os.access(target, os.W_OK):
        raise CliError(f"cannot write {path}: permission denied")
    folder = target.parent
    while not folder.exists():
        folder = folder.parent
    try:  # a real probe: permission bits do not tell root (or /proc) the truth
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise CliError(f"cannot write {path}: {exc.strerror or exc} in {folder}") from None


def write_figure(fig, path: str | Path, *, dpi: int = 130) -> None:
    """:func:`delaysusp.plotting.save_figure`; an unwritable path or format is one line (exit 2)."""
    from ..plotting import save_figure as save

    try:
        save(fig, path, dpi=dpi)
    except (OSError, ValueError) as exc:
        raise CliError(f"cannot write {path}: {exc}") from None


@contextlib.contextmanager
def figures_to_files() -> Iterator[None]:
    """Select matplotlib's Agg backend for the commands: figures go to files, no display needed.

    The backend is the CLI's choice; the library (:mod:`delaysusp.plotting`)
    selects none, so a notebook keeps its inline backend. Commands that draw
    nothing do not import matplotlib (a third of a second): unless it is
    already loaded, the choice travels in ``MPLBACKEND``, which matplotlib
    reads when first imported, and the variable is restored afterwards.
    """
    matplotlib = sys.modules.get("matplotlib")
    if matplotlib is not None:
        matplotlib.use("Agg")
        yield
        return
    before = os.environ.get("MPLBACKEND")
    os.environ["MPLBACKEND"] = "Agg"
    try:
        yield
    finally:
        if before is None:
            os.environ.pop("MPLBACKEND", None)
        else:
            os.environ["MPLBACKEND"] = before
