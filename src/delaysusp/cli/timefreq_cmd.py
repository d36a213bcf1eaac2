"""``delaysusp timefreq``: spectrograms and band power of simulated signals (paper Figs. 5-7)."""

from __future__ import annotations

import argparse

from ..model.outputs import OUTPUT_NAMES
from ..signals.timefreq import parse_bands
from ..studies.timefreq import TimeFrequencyResult, time_frequency_study
from .common import number, print_json, with_flags, write_figure
from .options import (
    SIMULATION_FLAGS,
    add_model_options,
    add_output_options,
    add_road_options,
    add_simulation_options,
    model_from_args,
    road_from_args,
    taus_from_args,
)
from .progress import progress_bar

NAME = "timefreq"
HELP = "spectrogram (STFT or wavelet) and band power of a simulated signal"

#: Parameters of :func:`~delaysusp.studies.timefreq.time_frequency_study` -> their flags.
FLAGS = {
    **SIMULATION_FLAGS,
    "sample_rate": "--sample-rate",
    "segment_length": "--segment-length",
    "hop": "--hop",
    "window": "--window",
}


def _bands(text: str):
    try:
        return parse_bands(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def configure(parser: argparse.ArgumentParser) -> None:
    add_model_options(parser)
    add_road_options(parser)
    add_simulation_options(parser)
    g = parser.add_argument_group("time-frequency analysis")
    g.add_argument(
        "--signal",
        choices=(*OUTPUT_NAMES, "all"),
        default="body_acceleration",
        help="signal to analyse (default: %(default)s; 'all' for the figure grid)",
    )
    g.add_argument(
        "--bands",
        type=_bands,
        default=None,
        help="bands LO:HI,LO:HI,... [Hz] (default: 20 Hz bands up to Nyquist)",
    )
    g.add_argument(
        "--method",
        choices=("stft", "cwt"),
        default="stft",
        help="short-time FFT or complex-Morlet wavelet (default: %(default)s)",
    )
    g.add_argument(
        "--sample-rate",
        type=number(minimum=0, exclusive=True, unit="Hz"),
        default=200.0,
        help="analysis sampling rate after anti-alias decimation [Hz] (default: %(default)g)",
    )
    g.add_argument(
        "--segment-length",
        type=number(minimum=4, integer=True),
        default=None,
        help="STFT window length [samples] (default: max(0.25 s, 1/16 record))",
    )
    g.add_argument(
        "--hop",
        type=number(minimum=1, integer=True),
        default=None,
        help="STFT hop [samples] (default: segment/4, Parseval-exact)",
    )
    g.add_argument("--window", default="hann", help="STFT window name (default: hann)")
    parser.add_argument("--out", metavar="FIG.png", help="spectrogram figure (shared colour scale)")
    parser.add_argument("--band-plot", metavar="FIG.png", help="band power vs time figure")
    add_output_options(parser, progress=True)


def format_summary(result: TimeFrequencyResult) -> str:
    lines = [
        f"Time-frequency analysis ({result.method}), c_r = {result.car.adjustable_damping:g} N*s/m,"
        f" analysis rate {result.sample_rate:g} Hz",
        "  crossing frequencies of the stability analysis [Hz]: "
        + (", ".join(f"{f:.3f}" for f in result.crossings_hz) or "none"),
    ]
    for item in result.items:
        status = f"DIVERGED at {item.diverged_at:.4g} s" if item.diverged else "ok"
        lines.append("")
        comfort = (
            f", ISO 2631 W_k-weighted RMS {item.weighted_rms_body_acceleration:.4g} m/s^2"
            if item.signal == "body_acceleration"
            else ""
        )
        lines.append(
            f"  {item.signal}, tau = {item.tau:g} s ({status}), total energy "
            f"{item.bands.total_energy:.6g}{comfort}"
        )
        lines.append("      band [Hz]        energy        share")
        for (lo, hi), e, s in zip(
            item.bands.bands, item.bands.energy, item.bands.share, strict=True
        ):
            lines.append(f"    {lo:7g}-{hi:<7g}  {e:12.5g}  {100 * s:8.2f} %")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    car = model_from_args(args)
    road = road_from_args(args)
    signals = OUTPUT_NAMES if args.signal == "all" else (args.signal,)
    try:
        with progress_bar("simulate + analyse", quiet=args.quiet, unit="delay") as bar:
            result = time_frequency_study(
                car,
                taus_from_args(args),
                road,
                args.duration,
                signals=signals,
                dt=args.dt,
                bands=args.bands,
                method=args.method,
                sample_rate=args.sample_rate,
                segment_length=args.segment_length,
                hop=args.hop,
                window=args.window,
                state_bound=args.state_bound,
                progress=bar,
            )
    except ValueError as exc:
        raise with_flags(exc, FLAGS) from None
    if args.out:
        from ..plotting.timefreq import plot_spectrograms

        grid = result.spectrogram_grid()
        write_figure(plot_spectrograms(grid, crossings_hz=result.crossings_hz)[0], args.out)
    if args.band_plot:
        from ..plotting.timefreq import plot_band_power

        first = signals[0]
        fig, _ = plot_band_power(result.band_power_by_tau(first), signal=first)
        write_figure(fig, args.band_plot)
    if args.json:
        print_json(result.to_dict())
    else:
        print(format_summary(result))
        for path in (args.out, args.band_plot):
            if path:
                print(f"  wrote {path}")
    return 0
