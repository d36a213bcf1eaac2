"""``delaysusp simulate``: time response of the delayed quarter car over a road."""

from __future__ import annotations

import argparse
import io
import math

from .._util.progress import track
from ..model.outputs import SIGNALS
from ..simulation.simulate import SimulationResult, simulate
from .common import CliError, print_json, with_flags, write_figure, write_text
from .damper_options import (
    DAMPER_FLAGS,
    add_damper_options,
    damper_from_args,
    damper_selected,
    refuse_damper_for_system,
)
from .options import SIMULATION_FLAGS, add_output_options, add_simulation_options, taus_from_args
from .progress import progress_bar
from .road_options import add_road_options, road_from_args, road_inputs
from .system_options import (
    SelectedSystem,
    add_delay_values_option,
    add_model_file_option,
    add_model_options,
    delays_from_args,
    model_from_args,
    refuse_delay_values,
    system_from_args,
)

__all__ = ["NAME", "HELP", "configure", "run", "series_csv", "format_summary"]

NAME = "simulate"
HELP = "time response over a road (speed bump, ISO 8608, step, sine, sweep, CSV profile)"


def configure(parser: argparse.ArgumentParser) -> None:
    add_model_options(parser)
    add_model_file_option(parser)
    add_road_options(parser)
    add_simulation_options(parser)
    add_delay_values_option(parser)
    add_damper_options(parser)
    parser.add_argument(
        "--out", metavar="SERIES.csv", help="write the series (unit-bearing headers)"
    )
    parser.add_argument("--plot", metavar="FIG.png", help="figure of the three signals vs time")
    add_output_options(parser, progress=True)


def series_csv(results: list[SimulationResult]) -> str:
    """CSV of ``t_s`` and every signal with its unit; one column set per delay.

    With several delays the columns get a ``_tau<value>s`` suffix; runs that
    diverged early leave their remaining cells empty. A damper model's runs
    add ``damper_force_N`` after the signals.
    """
    longest = max(results, key=lambda r: r.t.size)
    suffix = len(results) > 1
    columns = [(s.name, s.csv_header) for s in SIGNALS]
    if "damper_force" in results[0].signals:
        columns.append(("damper_force", "damper_force_N"))
    header = ["t_s"]
    for r in results:
        for _, col in columns:
            header.append(f"{col}_tau{r.tau:g}s" if suffix else col)
    buf = io.StringIO()
    buf.write(",".join(header) + "\n")
    for k, tk in enumerate(longest.t):
        row = [repr(float(tk))]
        for r in results:
            for name, _ in columns:
                row.append(repr(float(r.signals[name][k])) if k < r.t.size else "")
        buf.write(",".join(row) + "\n")
    return buf.getvalue()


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
            # a damper model's force is bounded: past tau* the car settles into a limit
            # cycle (delaysusp limitcycle) instead of growing without bound
            nonlinear = "damper_force" in r.signals and not r.diverged
            status += (
                " (equilibrium unstable at this delay: self-excited oscillation)"
                if nonlinear
                else " (unstable delay: oscillation grows)"
            )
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


def _linearly_stable(result: SimulationResult, car=None) -> bool:
    """Exact verdict of the stability analysis for the run's car (or ``car``) and delay."""
    from ..analysis.quasipoly import quasi_polynomial_from_dde
    from ..analysis.stability import analyze_delay_stability
    from ..model.quarter_car import quarter_car_dde

    tau = result.tau
    car = result.car if car is None else car
    # the crossings alone decide it (the delay-independent gain interval is not needed)
    qp = quasi_polynomial_from_dde(quarter_car_dde(car))
    return analyze_delay_stability(qp, max(tau, 1e-6)).is_stable_at(tau)


def _step(car, damper, args, tau, road) -> float:
    """Default step [s] of one delay: the linear car's, or the damper model's."""
    from ..simulation.simulate import step_for

    if damper is None:
        return step_for(car, None, tau, road.max_frequency, args.duration)
    from ..model.dampers import nonlinear_quarter_car
    from ..simulation.nonlinear import nonlinear_step

    system = nonlinear_quarter_car(car, damper, delay_on=args.delay_on)
    return nonlinear_step(system, tau, road.max_frequency, args.duration)


def _stable(result: SimulationResult, damper, args) -> bool | None:
    """The exact linear verdict: for a damper model, of its small-motion linear damper (else None)."""
    if damper is None:
        return _linearly_stable(result)
    c = damper.linear_damping(args.delay_on)
    if c is None:
        return None
    return _linearly_stable(result, result.car.with_adjustable_damping(c))


def _damper_lines(results: list[SimulationResult], damper, delay_on: str) -> str:
    """The damper model and its force per delay."""
    params = ", ".join(
        f"{k} = {'clipped-optimal' if v is None else format(v, 'g')}"
        for k, v in damper.to_dict().items()
        if k != "model"
    )
    lines = [f"  damper: {damper.name} ({params}), delay on the {delay_on}"]
    for r in results:
        lines.append(
            f"  tau = {r.tau:g} s: RMS damper force {r.rms['damper_force']:.6g} N, "
            f"peak {r.peak['damper_force']:.6g} N"
        )
    return "\n".join(lines)


def _comfort(result: SimulationResult) -> float | None:
    """ISO 2631-1 W_k-weighted RMS body acceleration [m/s^2]; None if diverged or too short."""
    return None if result.diverged else result.weighted_rms


def run(args: argparse.Namespace) -> int:
    car = model_from_args(args)
    system = system_from_args(args)
    damper = None
    refuse_damper_for_system(args, system)
    if damper_selected(args):
        damper = damper_from_args(args, car)
    if system is not None:
        return _run_system(args, system)
    refuse_delay_values(args)
    road = road_from_args(args)
    taus = taus_from_args(args)
    dt = args.dt
    if dt is None and len(taus) > 1:  # one time axis for the figure and the CSV
        dt = min(_step(car, damper, args, t, road) for t in taus)
    keep = True  # series are needed for the ISO 2631 weighting; one run's series are small

    results = []
    flags = {**SIMULATION_FLAGS, **DAMPER_FLAGS}
    with progress_bar("simulate", quiet=args.quiet or len(taus) < 2, unit="delay") as bar:
        for tau in track(taus, bar):
            try:
                if damper is None:
                    run = simulate(
                        car, tau, road, args.duration, dt,
                        output_series=keep, state_bound=args.state_bound,
                    )  # fmt: skip
                else:
                    from ..simulation.nonlinear import simulate_damper  # only with a damper model

                    run = simulate_damper(
                        car, damper, tau, road, args.duration, dt, delay_on=args.delay_on,
                        output_series=keep, state_bound=args.state_bound,
                    )  # fmt: skip
                results.append(run)
            except ValueError as exc:
                raise with_flags(exc, flags) from None
    if args.out:
        write_text(args.out, series_csv(results))
    if args.plot:
        from ..plotting.timeseries import plot_time_series

        title = f"c_r = {car.adjustable_damping:g} N*s/m, {road.to_dict()['kind']}"
        write_figure(plot_time_series(results, title=title)[0], args.plot, dpi=120)
    if args.json:
        dicts = [r.to_dict() for r in results]
        for d, r in zip(dicts, results, strict=True):
            if d["diverged_at"] is not None and not math.isfinite(d["diverged_at"]):
                d["diverged_at"] = None
            d["weighted_rms"] = {"body_acceleration": _comfort(r)}
            d["stable"] = _stable(r, damper, args)  # exact analysis: a growing run need not diverge
            if damper is not None:
                d["damper"] = {**damper.to_dict(), "delay_on": args.delay_on}
                d["units"]["damper_force"] = "N"
        # the first delay at top level (rms, peak, diverged, ...); every delay in "runs"
        print_json(dicts[0] if len(dicts) == 1 else {**dicts[0], "runs": dicts})
    else:
        print(format_summary(results))
        if damper is not None:
            print(_damper_lines(results, damper, args.delay_on))
        for path in (args.out, args.plot):
            if path:
                print(f"  wrote {path}")
    return 0


def _run_system(args: argparse.Namespace, system: SelectedSystem) -> int:
    """Simulate a ``--model`` system (preset or file) over the road, each delay of ``--tau``."""
    from ..simulation.system import simulate_system

    if args.plot:
        raise CliError("--plot draws the quarter car's signals; with --model use --out SERIES.csv")
    inputs = road_inputs(args, road_from_args(args), system)
    road, lags = inputs.road, inputs.lags
    dde = system.dde
    road_input = "all" if system.vehicle is not None else 0
    results = []
    with progress_bar("simulate", quiet=args.quiet or len(args.tau) < 2, unit="delay") as bar:
        for tau in track(taus_from_args(args), bar):
            delays = delays_from_args(args, dde, tau)
            try:
                results.append(
                    simulate_system(
                        dde,
                        delays,
                        road,
                        args.duration,
                        args.dt,
                        state_bound=args.state_bound,
                        road_input=road_input,
                        input_delays=lags,
                        input_y=inputs.input_y,
                        output_series=True,  # the ISO 2631-1 comfort needs the series
                    )
                )
            except ValueError as exc:
                raise with_flags(exc, SIMULATION_FLAGS) from None
    if args.out:
        write_text(args.out, _system_csv(results))
    if args.json:
        dicts = [{**r.to_dict(), "model": system.to_dict(), **inputs.to_dict()} for r in results]
        print_json(dicts[0] if len(dicts) == 1 else {**dicts[0], "runs": dicts})
        return 0
    names = list(results[0].rms)
    print(f"{system.title} over {road.to_dict()['kind']}, duration {args.duration:g} s")
    for line in inputs.describe(system):
        print(line)
    for r in results:
        state = f"DIVERGED at {r.diverged_at:.4g} s" if r.diverged else "ok"
        delays = ", ".join(f"{k} = {v:g} s" for k, v in r.delays.items())
        print(f"\n  {delays}, dt = {r.dt:.3g} s: {state}")
        print(f"    {'output':<32} {'RMS':>14} {'peak':>14}")
        for name in names:
            print(f"    {name:<32} {r.rms[name]:14.6g} {r.peak[name]:14.6g}")
        print(f"    {_comfort_line(r.comfort)}")
    if args.out:
        print(f"  wrote {args.out}")
    return 0


def _comfort_line(comfort) -> str:
    """One line of ISO 2631-1 comfort: each weighted a_w, its weighting, and the point value."""
    if comfort is None:
        return "ISO 2631-1 comfort: none (diverged, too short or no acceleration output)"
    units = {"W_k": "m/s^2", "W_d": "m/s^2", "W_e": "rad/s^2"}
    parts = [
        f"{name} {aw:.4g} {units[comfort.weighting[name]]} ({comfort.weighting[name]})"
        for name, aw in comfort.weighted_rms.items()
    ]
    vtv = "n/a" if comfort.point_vtv is None else f"{comfort.point_vtv:.4g} m/s^2"
    return f"ISO 2631-1 a_w: {', '.join(parts)}; point vibration total value a_v = {vtv}"


def _system_csv(results) -> str:
    """``t_s`` and every output of each run (``_run<k>`` suffix with several)."""
    longest = max(results, key=lambda r: r.t.size)
    suffix = len(results) > 1
    header = ["t_s"]
    for k, r in enumerate(results):
        header += [f"{name}_run{k}" if suffix else name for name in r.signals]
    buf = io.StringIO()
    buf.write(",".join(header) + "\n")
    for i, ti in enumerate(longest.t):
        row = [repr(float(ti))]
        for r in results:
            row += [repr(float(v[i])) if i < r.t.size else "" for v in r.signals.values()]
        buf.write(",".join(row) + "\n")
    return buf.getvalue()
