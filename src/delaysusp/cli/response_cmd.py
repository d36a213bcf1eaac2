"""``delaysusp response``: exact frequency response of the delayed quarter car (no Padé)."""

from __future__ import annotations

import argparse

import numpy as np

from ..analysis.response import (
    FrequencyResponse,
    iso8608_weighted_rms,
    quarter_car_frequency_response,
)
from ..analysis.stability import quarter_car_stability
from ..model.roads import KMH, ISO8608Road
from .common import (
    CliError,
    add_model_options,
    add_output_options,
    model_from_args,
    number,
    print_json,
)
from .simulate_cmd import _parse_taus

NAME = "response"
HELP = "exact frequency response H(i w) from road to body acceleration, travel and tire load"

OUTPUTS = ("body_acceleration", "suspension_travel", "tire_load")


def _frequencies(text: str) -> list[float]:
    conv = number(minimum=0, unit="Hz")
    values = [conv(s) for s in str(text).split(",") if s.strip()]
    if not values:
        raise argparse.ArgumentTypeError("no frequency given; allowed: numbers >= 0 [Hz]")
    return values


def configure(parser: argparse.ArgumentParser) -> None:
    add_model_options(parser)
    parser.add_argument(
        "--tau",
        type=_parse_taus,
        default=[0.0],
        help="delay tau [s], or a comma-separated list (default: 0)",
    )
    parser.add_argument(
        "--freq",
        type=_frequencies,
        default=None,
        help="frequencies [Hz], comma-separated (default: 0.1-100 Hz, 400 log points)",
    )
    parser.add_argument(
        "--plot", metavar="FIG.png", help="Bode-style gains, crossing frequencies marked"
    )
    g = parser.add_argument_group("ride comfort on an ISO 8608 road (from the exact response)")
    g.add_argument(
        "--iso-class",
        choices=tuple("ABCDEFGH"),
        type=str.upper,
        default="C",
        help="road class for the W_k-weighted comfort figure (default: %(default)s)",
    )
    g.add_argument(
        "--speed",
        type=number(minimum=0, exclusive=True, unit="km/h"),
        default=50.0,
        help="vehicle speed [km/h] for the comfort figure (default: %(default)g)",
    )
    add_output_options(parser)


def run(args: argparse.Namespace) -> int:
    car = model_from_args(args)
    taus = list(args.tau)
    freqs = args.freq if args.freq is not None else list(np.geomspace(0.1, 100.0, 400))
    try:
        responses: list[FrequencyResponse] = [
            quarter_car_frequency_response(car, tau, freqs) for tau in taus
        ]
        road = ISO8608Road(args.iso_class, args.speed * KMH, 0)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    analysis = quarter_car_stability(car, max(max(taus), 1e-6))
    crossings_hz = sorted(c.frequency_hz for c in analysis.crossings)
    comfort = [iso8608_weighted_rms(car, fr.tau, road) if fr.stable else None for fr in responses]
    if args.plot:
        from ..plotting import save_figure
        from ..plotting.timefreq import plot_frequency_response

        dense = [
            quarter_car_frequency_response(car, tau, np.geomspace(0.1, 100, 800)) for tau in taus
        ]
        fig, _ = plot_frequency_response(dense, crossings_hz=crossings_hz)
        try:
            save_figure(fig, args.plot)
        except (OSError, ValueError) as exc:
            raise CliError(f"cannot write {args.plot}: {exc}") from None
    per_delay = []
    for fr, aw in zip(responses, comfort, strict=True):
        item = fr.to_dict()
        item["weighted_rms_body_acceleration_iso8608"] = aw
        per_delay.append(item)
    if args.json:
        first = per_delay[0]
        out = {
            "model": car.to_dict(),
            "frequencies_hz": first["frequencies_hz"],
            **{name: first[name] for name in OUTPUTS},
            "tau": first["tau"],
            "stable": first["stable"],
            "units": {
                "body_acceleration": "(m/s^2)/m",
                "suspension_travel": "m/m",
                "tire_load": "N/m",
            },
            "crossing_frequencies_hz": crossings_hz,
            "comfort_road": road.to_dict(),
            "per_delay": per_delay,
        }
        print_json(out)
        return 0
    print(
        f"Exact frequency response, c_r = {car.adjustable_damping:g} N*s/m "
        "(road displacement to output)"
    )
    for fr, aw in zip(responses, comfort, strict=True):
        state = "stable" if fr.stable else "UNSTABLE: not a steady state"
        print(f"\n  tau = {fr.tau:g} s ({state})")
        print("    f [Hz]    |z2''/q| [(m/s^2)/m]  |travel/q| [m/m]  |tire load/q| [N/m]")
        for k, f in enumerate(fr.frequencies_hz):
            if args.freq is None and k % 40:
                continue
            print(
                f"    {f:<8.4g}  {fr.gain(OUTPUTS[0])[k]:20.6g}  {fr.gain(OUTPUTS[1])[k]:16.6g}"
                f"  {fr.gain(OUTPUTS[2])[k]:19.6g}"
            )
        if aw is not None:
            print(
                f"    ISO 2631 W_k-weighted RMS body acceleration on ISO 8608 class "
                f"{road.road_class} at {args.speed:g} km/h: {aw:.4g} m/s^2"
            )
    if args.plot:
        print(f"\n  wrote {args.plot}")
    return 0
