"""``delaysusp chart``: stability chart over two parameters (e.g. c_r and tau)."""

from __future__ import annotations

import argparse

from ..analysis.chart import MAX_CHART_CELLS, MAX_SPOT_CHECKS, check_chart_size, stability_chart
from ..model.axes import parse_axis
from ..model.parameters import CAR_PARAMETERS, DELAY
from .common import CliError, number, print_json, with_flags, write_figure, write_text
from .options import add_model_options, add_output_options, add_tau_option, model_from_args
from .progress import progress_bar

NAME = "chart"
HELP = "number of right-half-plane roots over a grid of two parameters (NAME:START:STOP:COUNT)"


def axis_names_help() -> str:
    """The axis names a chart takes, from the parameter table: ``tau [s] (delay), cr ...``."""
    names = []
    for p in (DELAY, *CAR_PARAMETERS):
        aliases = "/".join(a for a in p.aliases if a != p.name)
        names.append(f"{p.name}{f' ({aliases})' if aliases else ''} [{p.unit}]")
    return "; ".join(names)


def configure(parser: argparse.ArgumentParser) -> None:
    add_model_options(parser)
    names = axis_names_help()
    cells = f"at most {MAX_CHART_CELLS} cells in all"
    parser.add_argument(
        "--x",
        required=True,
        metavar="NAME:START:STOP:COUNT",
        help=f"x axis, e.g. cr:500:3000:251; NAME is one of {names}; {cells}",
    )
    parser.add_argument(
        "--y",
        required=True,
        metavar="NAME:START:STOP:COUNT",
        help="y axis, e.g. tau:0:0.3:301; NAME as for --x (at most one axis is tau)",
    )
    add_tau_option(parser, "fixed delay [s] when neither axis is tau", default=None)
    parser.add_argument("--out", metavar="FIG.png", help="write the chart figure")
    parser.add_argument("--csv", metavar="FILE.csv", help="write the grid: x, y, unstable_roots")
    parser.add_argument(
        "--spot-checks",
        type=number(minimum=0, integer=True),
        default=8,
        help=f"random cells re-checked with the spectral method, at most {MAX_SPOT_CHECKS} "
        "(default: %(default)d)",
    )
    add_output_options(parser, progress=True)


def run(args: argparse.Namespace) -> int:
    car = model_from_args(args)
    try:
        x = parse_axis(args.x)
        y = parse_axis(args.y)
        check_chart_size(x, y)  # before the progress bar, before anything is allocated
    except ValueError as exc:
        raise CliError(str(exc)) from None
    try:
        with progress_bar("stability chart", quiet=args.quiet) as bar:
            chart = stability_chart(
                x, y, car, tau=args.tau, spot_checks=int(args.spot_checks), progress=bar
            )
    except ValueError as exc:
        raise with_flags(exc, {"spot_checks": "--spot-checks"}) from None
    bad = chart.spot_check_mismatches
    if bad:  # a failed self-check is an error: the chart is not written or printed
        c = bad[0]
        raise CliError(
            f"spectral spot check failed at {x.name} = {c.x:g}, {y.name} = {c.y:g}: exact "
            f"analysis {c.analytic}, spectral method {c.spectral} roots with Re s > 0"
            + (
                f" ({len(bad) - 1} more of {len(chart.spot_checks)} checks disagree)"
                if len(bad) > 1
                else ""
            )
            + "; nothing written"
        )
    if args.csv:
        write_text(args.csv, chart.to_csv())
    if args.out:
        from ..plotting.chart import plot_stability_chart

        write_figure(plot_stability_chart(chart)[0], args.out)
    if args.json:
        print_json(chart.to_dict())
    else:
        d = chart.to_dict()
        print(f"stability chart {x} x {y}: {d['cells']} cells, {d['stable_cells']} stable")
        print(f"  histogram of roots with Re s > 0: {d['unstable_roots_histogram']}")
        if chart.delay_independent_cr:
            ivs = " U ".join(str(iv) for iv in chart.delay_independent_cr)
            print(f"  c_r stable for every delay: {ivs} N*s/m")
        ok = sum(c.agree for c in chart.spot_checks)
        unresolved = len(chart.spot_checks_unresolved)
        checked = len(chart.spot_checks) - unresolved
        print(
            f"  spectral spot checks: {ok}/{checked} agree"
            + (
                f" ({unresolved} beyond the spectral method's reach, not checked)"
                if unresolved
                else ""
            )
        )
        print(f"  exact fallback cells: {chart.fallback_cells}; {chart.seconds:.2f} s")
        for path in (args.csv, args.out):
            if path:
                print(f"  wrote {path}")
    return 0
