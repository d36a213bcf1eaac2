"""``delaysusp control``: compare control laws under one delay (exact stability and ride).

:func:`~delaysusp.cli.options.add_law_options` is shared with ``sweep`` and ``design``.

With ``--model`` (a preset or a vehicle file) every delayed damper gets the law,
its demand from its own points and delayed by its own delay
(:mod:`delaysusp.model.vehicle.control`); ``--delays``/``--delay NAME=S`` set
the delays, ``--side``/``--coherence`` the road under each side. Example::

    delaysusp control --model half-car --delays per-axle --delay tau_rear=0.03 \
        --law skyhook --gain 4000 --c-max 5000
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from dataclasses import replace

from .._util.progress import track
from ..analysis.law_stability import (
    law_stability,
    law_stability_chart,
    vehicle_law_stability_chart,
)
from ..analysis.stability import InconsistentCrossings
from ..model.axes import parse_axis
from ..model.control_laws import LAWS, ControlLaw
from ..model.parameters import parameter
from ..model.quarter_car import QuarterCar
from ..simulation.simulate import simulate
from .common import CliError, print_json, with_flags
from .options import (
    LAW_FLAGS,
    add_duration_option,
    add_law_options,
    add_output_options,
    add_tau_max_option,
    add_tau_option,
    law_from_args,
)
from .progress import progress_bar
from .road_options import add_road_options, road_from_args, road_inputs
from .system_options import (
    add_delay_values_option,
    add_model_file_option,
    add_model_options,
    model_from_args,
    refuse_delay_values,
    system_from_args,
)
from .vehicle_laws import without_cr

__all__ = ["NAME", "HELP", "configure", "run"]

NAME = "control"
HELP = "semi-active control laws under delay: exact stability windows, charts, ride comparison"


def configure(parser: argparse.ArgumentParser) -> None:
    add_model_options(parser)
    add_model_file_option(parser)
    add_law_options(parser, allow_all=True)
    add_road_options(parser)
    g = parser.add_argument_group("analysis")
    add_tau_option(g, "delay for the ride comparison [s] (default: %(default)g)", default=0.02)
    add_delay_values_option(g)
    add_tau_max_option(
        g, "delay range of the stability analysis [s] (default: %(default)g)", default=0.2
    )
    add_duration_option(
        g, "simulated time of the ride comparison [s] (default: %(default)g)", default=5.0
    )
    g.add_argument("--no-simulate", action="store_true", help="stability only, no ride comparison")
    g.add_argument(
        "--chart-gain",
        metavar="gain:START:STOP:COUNT",
        help="(gain, tau) stability chart of one linear law; needs --chart-tau",
    )
    g.add_argument("--chart-tau", metavar="tau:START:STOP:COUNT", help="delay axis of the chart")
    g.add_argument(
        "--plot", metavar="FIG.png", help="figure of the chart (needs --chart-gain, --chart-tau)"
    )
    g.add_argument(
        "--csv",
        metavar="FILE.csv",
        help="chart as gain,tau_s,unstable_roots (needs --chart-gain, --chart-tau)",
    )
    add_output_options(parser, progress=True)


def _fmt_windows(windows) -> str:
    return ", ".join(f"[{a * 1e3:.4g}, {b * 1e3:.4g}]" for a, b in windows[:4]) + (
        " ..." if len(windows) > 4 else ""
    )


def _refuse_chart_outputs(args: argparse.Namespace) -> None:
    """``--plot`` and ``--csv`` write the chart: refused without its axes."""
    for flag, value in (("--plot", args.plot), ("--csv", args.csv)):
        if value:
            raise CliError(
                f"{flag} writes the (gain, tau) chart: give --chart-gain and --chart-tau too"
            )


def run(args: argparse.Namespace) -> int:
    try:
        return _run(args)
    except InconsistentCrossings as exc:  # round-off in a degenerate case: say it, no traceback
        raise CliError(str(exc)) from None


def _run(args: argparse.Namespace) -> int:
    car = model_from_args(args)
    system = system_from_args(args)
    road = road_from_args(args)
    names = list(LAWS) if args.law == "all" else [args.law]
    if system is not None:
        return _run_vehicle(args, system, road, names)
    refuse_delay_values(args)
    if args.chart_gain or args.chart_tau:
        return _chart(args, car, names)
    _refuse_chart_outputs(args)
    laws = [_checked_law(args, name) for name in names]  # bad law options: error before the bar
    with progress_bar("control laws", quiet=args.quiet, unit="law") as bar:
        rows = [_law_row(args, car, road, law) for law in track(laws, bar)]
    if args.json:
        print_json({"tau_s": args.tau, "road": road.to_dict(), "laws": rows})
        return 0
    _print_stability(args, road, rows)
    if not args.no_simulate:
        _print_ride(rows)
    return 0


def _checked_law(args, name: str) -> ControlLaw:
    """The law from the flags, its gain and damper band within the parameter table's ranges."""
    law = law_from_args(args, name)
    values = {"gain": law.gain, "c_min": args.c_min, "c_max": args.c_max}
    for key, value in values.items():
        if value is None or (key == "gain" and not law.linear_law):
            continue
        try:
            parameter(key).check(value)
        except ValueError as exc:
            raise with_flags(exc, LAW_FLAGS) from None
    return law


def _simulate(car, tau, road, duration, law: ControlLaw, damper: str):
    try:
        return simulate(car, tau, road, duration, law=law)
    except ValueError as exc:  # e.g. a step count the integrator refuses
        raise with_flags(
            ValueError(f"ride of {law.name} ({damper} damper): {exc}"), {"duration": "--duration"}
        ) from None


def _law_row(args, car, road, law: ControlLaw) -> dict:
    """Exact stability and the ride of one law (both dampers for a linear law)."""
    row: dict = {"law": law.to_dict(), "description": law.describe()}
    if law.linear_law:
        st = law_stability(car, law, max(args.tau_max, args.tau))
        row["stability"] = st.to_dict()
        row["stable_at_tau"] = st.analysis.is_stable_at(args.tau)
    if not args.no_simulate:
        variants = (
            [("semiactive", replace(law, semiactive=True)), ("ideal", law.ideal())]
            if law.linear_law
            else [("semiactive", law)]
        )
        for damper, lw in variants:
            r = _simulate(car, args.tau, road, args.duration, lw, damper)
            row[damper] = {
                "rms": r.rms,
                "weighted_rms_body_acceleration": r.weighted_rms,
                "tire_load_ratio": r.tire_load_ratio,
                "diverged": r.diverged,
                "diverged_at": r.diverged_at,
            }
    return row


def _print_stability(args, road, rows: list[dict]) -> None:
    print(
        f"Control laws through the delayed damper; ride at tau = {args.tau:g} s over "
        f"{road.to_dict()['kind']}, {args.duration:g} s; damper band "
        f"[{args.c_min:g}, {args.c_max:g}] N*s/m"
    )
    print()
    print("  law            gain     delay-indep. gain   critical delay [ms]  stable windows [ms]")
    for row in rows:
        law = row["law"]
        st = row.get("stability")
        gain = law.get("cr", law.get("sky_gain", law.get("ground_gain", law.get("hybrid_gain"))))
        if gain is None:
            gain = law["c_max"]
        if st is None:
            print(f"  {law['law']:<13}  {gain:<7g}  (switching law: no linear analysis)")
            continue
        from ..analysis.gain_intervals import GainInterval

        ivs = [GainInterval(**d) for d in st["delay_independent_gain_detail"]]
        crit = st["critical_delay"]
        print(
            f"  {law['law']:<13}  {gain:<7g}  {', '.join(str(i) for i in ivs) or 'none':<18}  "
            f"{'none' if crit is None else f'{crit * 1e3:.4g}':<19}  "
            f"{_fmt_windows(st['stable_delay_intervals'])}"
        )


def _print_ride(rows: list[dict]) -> None:
    print()
    print(
        "  law            damper       a_w [m/s^2]  RMS z2'' [m/s^2]  RMS travel [m]  "
        "RMS tire load [N]  status"
    )
    for row in rows:
        for damper in ("semiactive", "ideal"):
            r = row.get(damper)
            if r is None:
                continue
            status = f"DIVERGED at {r['diverged_at']:.3g} s" if r["diverged"] else "ok"
            if damper == "ideal" and not row.get("stable_at_tau", True):
                status += " (linear law unstable at this tau: grows)"
            aw = r["weighted_rms_body_acceleration"]
            print(
                f"  {row['law']['law']:<13}  {damper:<11}  {aw:11.4g}  "
                f"{r['rms']['body_acceleration']:16.4g}  {r['rms']['suspension_travel']:14.4g}"
                f"  {r['rms']['tire_load']:17.4g}  {status}"
            )
    print()
    print(
        "  a_w: ISO 2631-1 W_k weighted RMS body acceleration; semi-active: force clipped to "
        "[c_min v, c_max v] at the current relative velocity (never does positive work)"
    )


def _chart(args, car, names) -> int:
    if not (args.chart_gain and args.chart_tau):
        raise CliError("--chart-gain and --chart-tau go together")
    if len(names) != 1:
        raise CliError("a chart needs one --law")
    try:
        ga = parse_axis(args.chart_gain, control=True)
        ta = parse_axis(args.chart_tau)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    if not ta.is_delay:
        raise CliError("--chart-tau must be a tau axis, e.g. tau:0:0.1:101")
    if ga.parameter not in ("gain", "adjustable_damping", "sky_gain", "ground_gain"):
        raise CliError(
            f"--chart-gain must be the law's gain axis, e.g. gain:0:3000:101; got {ga.name!r}"
        )
    vehicle = not isinstance(car, QuarterCar)
    law = _checked_law(without_cr(args) if vehicle else args, names[0])
    if not law.linear_law:
        raise CliError(f"{law.name} is switching: no exact linear chart")
    try:
        if vehicle:  # the same gain on every delayed damper, all delays equal
            chart = vehicle_law_stability_chart(car.model, law, ga.values, ta.values)
        else:
            chart = law_stability_chart(car, law, ga.values, ta.values)
    except ValueError as exc:
        raise CliError(f"--chart-gain {ga} --chart-tau {ta}: {exc}") from None
    try:
        if args.csv:
            from .._util.fileio import atomic_write_text

            atomic_write_text(args.csv, chart.to_csv())
        if args.plot:
            from ..plotting import save_figure
            from ..plotting.design import plot_law_chart

            fig, _ = plot_law_chart(chart)
            save_figure(fig, args.plot, dpi=120)
    except OSError as exc:
        raise CliError(f"cannot write {exc.filename or 'output'}: {exc.strerror}") from None
    if args.json:
        print_json(chart.to_dict())
    else:
        stable = chart.stable
        print(
            f"{law.name} (ideal delayed force): {stable.sum()} of {stable.size} cells stable; "
            "delay-independent gains: "
            + (", ".join(str(i) for i in chart.delay_independent_gain) or "none")
        )
        for path in (args.csv, args.plot):
            if path:
                print(f"  wrote {path}")
    return 0


# ---------------------------------------------------------------------------
# --model: the law on every delayed damper of a vehicle


def _run_vehicle(args, system, road, names: list[str]) -> int:
    """``control --model``: each law on every delayed damper, exact stability and the rides."""
    from ..model.vehicle.control import laws_per_damper
    from .system_options import delays_from_args
    from .vehicle_laws import (
        describe_law,
        law_dict,
        plant_from_args,
        ride_dict,
        vehicle_law_from_args,
    )

    plant = plant_from_args(args, system, "control")
    inputs = road_inputs(args, road, system)
    delays = delays_from_args(args, plant.model.dde, args.tau)
    if args.chart_gain or args.chart_tau:
        return _chart(args, plant, names)
    _refuse_chart_outputs(args)
    laws = []
    for name in names:
        _checked_law(without_cr(args), name)  # flags in the parameter table's ranges
        laws.append(vehicle_law_from_args(args, plant, name))
    rows = []
    with progress_bar("control laws", quiet=args.quiet, unit="law") as bar:
        for law in track(laws, bar):
            each = laws_per_damper(plant.model, law)
            first = each[0]
            # a law per damper is described damper by damper, a shared law by itself
            text = describe_law(law) if isinstance(law, Mapping) else first.describe()
            row: dict = {"law": law_dict(law), "description": text}
            if first.linear_law:
                try:
                    st = plant.stability(
                        law,
                        max(args.tau_max, max(delays.values())),
                        delays,
                        delay_independent=plant.model.dde.order <= _GAIN_STATES,
                        ray=True,
                    )
                except ValueError as exc:
                    raise CliError(f"stability of {first.name}: {exc}") from None
                row["stability"] = st.to_dict()
                row["stable_at_tau"] = bool(st.stable_at_delays)
            if not args.no_simulate:
                variants = [("semiactive", _semiactive(law))]
                if first.linear_law:
                    variants.append(("ideal", _ideal(law)))
                for damper, lw in variants:
                    try:
                        r = plant.ride(lw, delays, inputs.road, args.duration)
                    except ValueError as exc:
                        raise with_flags(
                            ValueError(f"ride of {first.name} ({damper} damper): {exc}"),
                            {"duration": "--duration"},
                        ) from None
                    row[damper] = ride_dict(r)
            rows.append(row)
    if args.json:
        print_json(
            {
                "tau_s": args.tau,
                "delays_s": delays,
                "road": inputs.road.to_dict(),
                **inputs.to_dict(),
                "model": system.to_dict(),
                "laws": rows,
            }
        )
        return 0
    _print_vehicle(args, system, inputs, delays, rows)
    return 0


#: Largest model whose delay-independent gains ``control`` computes (the full car's 14 states
#: take several seconds: its column says n/a).
_GAIN_STATES = 8


def _each(law, fn):
    if isinstance(law, ControlLaw):
        return fn(law)
    return {k: fn(v) for k, v in law.items()}


def _semiactive(law):
    return _each(law, lambda lw: replace(lw, semiactive=True))


def _ideal(law):
    return _each(law, lambda lw: lw.ideal())


def _print_vehicle(args, system, inputs, delays, rows) -> None:
    from .vehicle_laws import describe_ride

    where = ", ".join(f"{k} = {v:g} s" for k, v in delays.items())
    print(
        f"Control laws on every delayed damper of {system.title}; ride at {where} over "
        f"{inputs.road.to_dict()['kind']}, {args.duration:g} s; damper band "
        f"[{args.c_min:g}, {args.c_max:g}] N*s/m"
    )
    for line in inputs.describe(system):
        print(line)
    print()
    print(
        "  law            gain        delay-indep. gain   critical delay [ms]  "
        "stable windows [ms] (all delays equal)   at the delays"
    )
    for row in rows:
        law = row["law"]
        st = row.get("stability")
        gain = law.get("cr", law.get("sky_gain", law.get("ground_gain", law.get("hybrid_gain"))))
        gain = law["c_max"] if gain is None else gain
        if "per_damper" in law and law["law"] == "constant":
            gains = {v["cr"] for v in law["per_damper"].values()}
            gain = f"{gains.pop():g}" if len(gains) == 1 else "per damper"
        else:
            gain = f"{gain:g}"
        if st is None:
            print(f"  {law['law']:<13}  {gain:<10}  (switching law: no linear analysis)")
            continue
        from ..analysis.gain_intervals import GainInterval

        ivs = [GainInterval(**d) for d in st["delay_independent_gain_detail"]]
        indep = ", ".join(str(i) for i in ivs) or (
            "none"
            if "per_damper" not in law and st["delay_independent_gain"] is not None
            else "n/a"
        )
        crit = st["critical_delay"]
        at = "stable" if row["stable_at_tau"] else "UNSTABLE"
        print(
            f"  {law['law']:<13}  {gain:<10}  {indep:<18}  "
            f"{'none' if crit is None else f'{crit * 1e3:.4g}':<19}  "
            f"{_fmt_windows(st['stable_delay_intervals']):<38}  {at}"
        )
    for row in rows:
        ray = (row.get("stability") or {}).get("ray_margin")
        if ray is not None:
            at = ", ".join(f"{k} = {v * 1e3:.4g} ms" for k, v in ray["delays"].items())
            print(
                f"  {row['law']['law']}: along the ray through the delays the first root crosses "
                f"at {ray['s']:.4g} times them ({at}, {ray['omega'] / (2 * 3.141592653589793):.4g} Hz)"
            )
    if args.no_simulate:
        return
    for row in rows:
        for damper in ("semiactive", "ideal"):
            r = row.get(damper)
            if r is None:
                continue
            status = f"DIVERGED at {r['diverged_at']:.3g} s" if r["diverged"] else "ok"
            vtv = r["point_vtv"]
            print(
                f"\n  {row['law']['law']} ({damper} damper): {status}; point vibration total "
                f"value a_v = {'n/a' if vtv is None else f'{vtv:.4g} m/s^2'}"
            )
            for line in describe_ride(r):
                print(line)
    print()
    print(
        "  a_w: ISO 2631-1 weighted RMS (W_k vertical, W_e pitch and roll); semi-active: each "
        "damper's force clipped to [c_min v, c_max v] at its current relative velocity"
    )
