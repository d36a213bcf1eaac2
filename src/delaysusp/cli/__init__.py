"""Command-line interface: ``delaysusp <command> [options]``.

Each subcommand lives in its own module exposing ``NAME``, ``HELP``,
``configure(parser)`` and ``run(args) -> int``. The CLI only parses and
prints; the library computes.
"""

from __future__ import annotations

import sys

from .. import __version__
from . import chart_cmd, control_cmd, design_cmd, roots_cmd, simulate_cmd, stability_cmd, sweep_cmd
from .common import CliError, Parser, apply_config

__all__ = ["main", "COMMANDS"]

COMMANDS = [stability_cmd, roots_cmd, chart_cmd, simulate_cmd, control_cmd, sweep_cmd, design_cmd]


def build_parser() -> tuple[Parser, dict[str, Parser]]:
    parser = Parser(
        prog="delaysusp",
        description="Stability and ride of quarter-car suspensions whose damper acts with a delay.",
    )
    parser.add_argument("--version", action="version", version=f"delaysusp {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    subparsers = {}
    for module in COMMANDS:
        p = sub.add_parser(module.NAME, help=module.HELP, description=module.HELP)
        module.configure(p)
        p.set_defaults(_run=module.run)
        subparsers[module.NAME] = p
    return parser, subparsers


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit status (2 for bad input)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser, subparsers = build_parser()
    try:
        if argv and argv[0] in subparsers:
            apply_config(subparsers[argv[0]], argv[1:], argv[0])
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help(sys.stderr)
            return 2
        return int(args._run(args) or 0)
    except CliError as exc:
        print(f"{exc.prog}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into e.g. `head`
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print("delaysusp: interrupted", file=sys.stderr)
        return 130
