"""``delaysusp simulate``: time response of the delayed quarter car over a road.

:func:`add_road_options` / :func:`road_from_args` and
:func:`add_simulation_options` / :func:`taus_from_args` are shared with the
other time-domain commands.
"""

from __future__ import annotations

import argparse
import io
import math

from .._util.fileio import atomic_write_text
from .._util.progress import track
from ..model.outputs import SIGNALS
from ..model.roads import (
    KMH,
    ISO8608Road,
    ProfileRoad,
    Road,
    SineRoad,
    SpeedBump,
    StepRoad,
    SweptSineRoad,
)
from ..simulation.integrate import DEFAULT_STATE_BOUND
from ..simulation.simulate import SimulationResult, simulate
from .common import (
    CliError,
    add_model_options,
    add_output_options,
    model_from_args,
    number,
    print_json,
)
from .progress import progress_bar

__all__ = [
    "NAME",
    "HELP",
    "configure",
    "run",
    "add_road_options",
    "road_from_args",
    "add_simulation_options",
    "taus_from_args",
    "write_series_csv",
]

NAME = "simulate"
HELP = "time response over a road (speed bump, ISO 8608, step, sine, sweep, CSV profile)"

ROADS = ("bump", "iso8608", "step", "sine", "sweep", "csv")
#: Default speed per road [km/h] when ``--speed`` is not given.
DEFAULT_SPEED_KMH = {"bump": 10.0, "iso8608": 50.0, "csv": 36.0}


def add_road_options(parser: argparse.ArgumentParser) -> None:
    """``--road`` and the options of each road kind."""
    g = parser.add_argument_group("road")
    g.add_argument("--road", choices=ROADS, default="bump", help="road input (default: bump)")
    g.add_argument(
        "--speed",
        type=number(minimum=0, exclusive=True, unit="km/h"),
        default=None,
        help="vehicle speed [km/h] (default: 10 for bump, 50 for iso8608, 36 for csv)",
    )
    g.add_argument(
        "--bump-height",
        type=number(minimum=0, unit="m"),
        default=SpeedBump.height,
        help="bump height h [m] (eq. 39; default: %(default)g)",
    )
    g.add_argument(
        "--bump-length",
        type=number(minimum=0, exclusive=True, unit="m"),
        default=SpeedBump.length,
        help="bump length L [m] (eq. 39; default: %(default)g)",
    )
    g.add_argument(
        "--bump-start",
        type=number(minimum=0, unit="s"),
        default=SpeedBump.start,
        help="time the tire reaches the bump [s] (default: %(default)g)",
    )
    g.add_argument(
        "--iso-class",
        choices=tuple("ABCDEFGH"),
        type=str.upper,
        default="C",
        help="ISO 8608 road class (default: %(default)s)",
    )
    g.add_argument(
        "--seed",
        type=number(minimum=0, integer=True),
        default=0,
        help="random seed of the ISO 8608 road (default: %(default)s)",
    )
    g.add_argument(
        "--step-height", type=number(unit="m"), default=0.01, help="step height [m] (default: 0.01)"
    )
    g.add_argument(
        "--start",
        type=number(minimum=0, unit="s"),
        default=0.25,
        help="start time of step/sine/sweep/csv inputs [s] (default: %(default)g)",
    )
    g.add_argument(
        "--amplitude",
        type=number(unit="m"),
        default=0.01,
        help="sine/sweep amplitude [m] (default: %(default)g)",
    )
    g.add_argument(
        "--frequency",
        type=number(minimum=0, exclusive=True, unit="Hz"),
        default=1.0,
        help="sine frequency [Hz] (default: %(default)g)",
    )
    g.add_argument(
        "--f-start",
        type=number(minimum=0, exclusive=True, unit="Hz"),
        default=0.5,
        help="sweep start frequency [Hz] (default: %(default)g)",
    )
    g.add_argument(
        "--f-end",
        type=number(minimum=0, exclusive=True, unit="Hz"),
        default=20.0,
        help="sweep end frequency [Hz] (default: %(default)g)",
    )
    g.add_argument(
        "--sweep-time",
        type=number(minimum=0, exclusive=True, unit="s"),
        default=None,
        help="sweep duration [s] (default: the simulated duration minus --start)",
    )
    g.add_argument(
        "--profile",
        metavar="FILE.csv",
        help="road profile for --road csv: rows 'distance_m,height_m'",
    )


def _parse_taus(text) -> list[float]:
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        items = [text]
    elif isinstance(text, list):
        items = text
    else:
        items = [s for s in str(text).split(",") if s.strip()]
    conv = number(minimum=0, unit="s")
    taus = [conv(s) for s in items]
    if not taus:
        raise argparse.ArgumentTypeError(
            "no delay given; allowed: numbers >= 0 [s], comma-separated"
        )
    return taus


def add_simulation_options(parser: argparse.ArgumentParser, *, tau_list: bool = True) -> None:
    """``--tau`` (a list when ``tau_list``), ``--duration``, ``--dt``, ``--state-bound``."""
    g = parser.add_argument_group("simulation")
    g.add_argument(
        "--tau",
        type=_parse_taus if tau_list else number(minimum=0, unit="s"),
        default=[0.0] if tau_list else 0.0,
        help="damper delay tau [s]"
        + (", or a comma-separated list (one figure)" if tau_list else "")
        + " (default: 0)",
    )
    g.add_argument(
        "--duration",
        type=number(minimum=0, exclusive=True, unit="s"),
        default=10.0,
        help="simulated time and RMS window [s] (default: %(default)g)",
    )
    g.add_argument(
        "--dt",
        type=number(minimum=0, exclusive=True, unit="s"),
        default=None,
        help="integration step [s] (default: from the fastest mode, duration and tau)",
    )
    g.add_argument(
        "--state-bound",
        type=number(minimum=0, exclusive=True),
        default=DEFAULT_STATE_BOUND,
        help="stop as diverged when a state exceeds this [m, m/s] (default: %(default)g)",
    )


def taus_from_args(args: argparse.Namespace) -> list[float]:
    """The delays [s] as a list."""
    return list(args.tau) if isinstance(args.tau, list) else [float(args.tau)]


def road_from_args(args: argparse.Namespace) -> Road:
    """Build the road from parsed options (speed converted from km/h to m/s)."""
    kind = args.road
    kmh = args.speed if args.speed is not None else DEFAULT_SPEED_KMH.get(kind, 10.0)
    v = kmh * KMH
    try:
        if kind == "bump":
            return SpeedBump(args.bump_height, args.bump_length, v, args.bump_start)
        if kind == "iso8608":
            return ISO8608Road(args.iso_class, v, int(args.seed))
        if kind == "step":
            return StepRoad(args.step_height, args.start)
        if kind == "sine":
            return SineRoad(args.amplitude, args.frequency, args.start)
        if kind == "sweep":
            sweep_time = args.sweep_time
            if sweep_time is None:
                sweep_time = args.duration - args.start
                if sweep_time <= 0:
                    raise ValueError("--start must be before the end of --duration")
            return SweptSineRoad(args.amplitude, args.f_start, args.f_end, sweep_time, args.start)
        if kind == "csv":
            if not args.profile:
                raise ValueError("--road csv needs --profile FILE.csv")
            return ProfileRoad.from_csv(args.profile, v, start=args.start)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    raise CliError(f"unknown road {kind!r}")  # pragma: no cover - argparse choices


def configure(parser: argparse.ArgumentParser) -> None:
    add_model_options(parser)
    add_road_options(parser)
    add_simulation_options(parser)
    parser.add_argument(
        "--out", metavar="SERIES.csv", help="write the series (unit-bearing headers)"
    )
    parser.add_argument("--plot", metavar="FIG.png", help="figure of the three signals vs time")
    add_output_options(parser, progress=True)


def write_series_csv(path, results: list[SimulationResult]) -> None:
    """Atomically write ``t_s`` and every signal with its unit; one column set per delay.

    With several delays the columns get a ``_tau<value>s`` suffix; runs that
    diverged early leave their remaining cells empty.
    """
    longest = max(results, key=lambda r: r.t.size)
    suffix = len(results) > 1
    header = ["t_s"]
    for r in results:
        for signal in SIGNALS:
            col = signal.csv_header
            header.append(f"{col}_tau{r.tau:g}s" if suffix else col)
    buf = io.StringIO()
    buf.write(",".join(header) + "\n")
    for k, tk in enumerate(longest.t):
        row = [repr(float(tk))]
        for r in results:
            for signal in SIGNALS:
                row.append(repr(float(r.signals[signal.name][k])) if k < r.t.size else "")
        buf.write(",".join(row) + "\n")
    atomic_write_text(path, buf.getvalue())


def format_summary(results: list[SimulationResult]) -> str:
    """Readable table of RMS and peak values per delay."""
    r0 = results[0]
    road = r0.road.to_dict() if r0.road is not None else {}
    lines = [
        f"Quarter car over {road.get('kind', 'road')}, c_r = "
        f"{r0.car.adjustable_damping:g} N*s/m, duration {r0.duration:g} s",
        "",
        "  tau [s]   dt [s]     RMS z2'' [m/s^2]  RMS travel [m]  RMS tire load [N]"
        "  peak z2''    peak travel  peak tire load  status",
    ]
    for r in results:
        status = f"DIVERGED at {r.diverged_at:.4g} s" if r.diverged else "ok"
        if not _linearly_stable(r):
            status += " (unstable delay: oscillation grows)"
        lines.append(
            f"  {r.tau:<8g}  {r.dt:<9.3g}  {r.rms['body_acceleration']:16.6g}"
            f"  {r.rms['suspension_travel']:14.6g}  {r.rms['tire_load']:17.6g}"
            f"  {r.peak['body_acceleration']:10.5g}  {r.peak['suspension_travel']:11.5g}"
            f"  {r.peak['tire_load']:14.6g}  {status}"
        )
    lines.append("")
    lines.append(
        "  RMS over the window sqrt((1/T) int y^2 dt); tire load is dynamic, k1 (z1 - q); "
        "peak |tire load| / static: "
        + ", ".join(f"{r.tire_load_peak_ratio:.3g}" for r in results)
        + "; unloading / static (> 1: wheel lifts off): "
        + ", ".join(
            f"{r.tire_liftoff_ratio:.3g}" for r in results if r.tire_liftoff_ratio is not None
        )
    )
    return "\n".join(lines)


def _linearly_stable(result: SimulationResult) -> bool:
    """Exact verdict of the stability analysis for the run's car and delay."""
    from ..analysis.stability import quarter_car_stability

    tau = result.tau
    return quarter_car_stability(result.car, max(tau, 1e-6)).is_stable_at(tau)


def _comfort(result: SimulationResult) -> float | None:
    """ISO 2631-1 W_k-weighted RMS body acceleration [m/s^2]; None if diverged or too short."""
    from ..signals.comfort import weighted_rms

    acc = result.signals.get("body_acceleration")
    if result.diverged or acc is None or acc.size < 2:
        return None
    return weighted_rms(acc, result.dt)


def run(args: argparse.Namespace) -> int:
    car = model_from_args(args)
    road = road_from_args(args)
    taus = taus_from_args(args)
    dt = args.dt
    if dt is None and len(taus) > 1:  # one time axis for the figure and the CSV
        from ..model.quarter_car import quarter_car_dde
        from ..simulation.integrate import default_step

        dde = quarter_car_dde(car)
        dt = min(default_step(dde, t, road.max_frequency, args.duration) for t in taus)
    keep = True  # series are needed for the ISO 2631 weighting; one run's series are small

    results = []
    with progress_bar("simulate", quiet=args.quiet or len(taus) < 2, unit="delay") as bar:
        for tau in track(taus, bar):
            try:
                results.append(
                    simulate(
                        car,
                        tau,
                        road,
                        args.duration,
                        dt,
                        output_series=keep,
                        state_bound=args.state_bound,
                    )
                )
            except ValueError as exc:
                raise CliError(str(exc)) from None
    if args.out:
        write_series_csv(args.out, results)
    if args.plot:
        from ..plotting.timeseries import save_time_series

        save_time_series(
            args.plot,
            results,
            title=f"c_r = {car.adjustable_damping:g} N*s/m, {road.to_dict()['kind']}",
        )
    if args.json:
        dicts = [r.to_dict() for r in results]
        for d, r in zip(dicts, results, strict=True):
            if d["diverged_at"] is not None and not math.isfinite(d["diverged_at"]):
                d["diverged_at"] = None
            d["weighted_rms"] = {"body_acceleration": _comfort(r)}
            d["stable"] = _linearly_stable(r)  # exact analysis: a growing run need not diverge yet
        # the first delay at top level (rms, peak, diverged, ...); every delay in "runs"
        print_json(dicts[0] if len(dicts) == 1 else {**dicts[0], "runs": dicts})
    else:
        print(format_summary(results))
        for path in (args.out, args.plot):
            if path:
                print(f"  wrote {path}")
    return 0
