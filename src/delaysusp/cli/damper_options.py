"""The damper-model options: ``--damper-model``, ``--force-limit``, ``--delay-on``, ``--damper-param``.

One definition for every command that simulates a real damper (``simulate``,
``timefreq``, ``limitcycle``, ``identify``). The models are those of
:mod:`delaysusp.model.dampers`. (The control-law options' ``--damper
{ideal,semiactive}`` is another flag: which damper realises a control law.)
"""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from .common import CliError

if TYPE_CHECKING:
    from ..model.dampers import Damper
    from ..model.quarter_car import QuarterCar

__all__ = [
    "add_damper_options",
    "damper_from_args",
    "damper_selected",
    "refuse_damper_for_system",
    "DAMPER_FLAGS",
]

#: Library parameter names -> the flags that set them (for :func:`~delaysusp.cli.common.with_flags`).
DAMPER_FLAGS = {"force_limit": "--force-limit", "delay_on": "--delay-on"}


def _param(text: str) -> tuple[str, float]:
    name, sep, value = str(text).partition("=")
    name = name.strip().replace("-", "_")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"{text!r}: give NAME=VALUE (e.g. eta=190)")
    try:
        number = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: {value!r} is not a number") from None
    if not math.isfinite(number):
        raise argparse.ArgumentTypeError(f"{text!r}: the value must be finite")
    return name, number


def _force_limit(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number; allowed: > 0 [N]") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: allowed: a finite number > 0 [N]")
    return value


def _models() -> dict:
    """The registry of damper models (imported when a damper option is used or shown)."""
    from ..model.dampers import DAMPER_MODELS

    return DAMPER_MODELS


class _ModelNames:
    """``--damper-model``'s choices, read from the registry only when argparse looks.

    The models' dataclasses cost a plain ``simulate`` 11 ms of imports; argparse
    checks a given value with ``in`` and lists the names by iterating.
    """

    def __contains__(self, name: object) -> bool:
        return name in _models()

    def __iter__(self):
        return iter(_models())


class _ParamAction(argparse.Action):
    """``--damper-param`` (append): its help lists each model's parameters, built when shown."""

    def __init__(self, option_strings, dest, **kwargs):
        kwargs.setdefault("default", [])
        super().__init__(option_strings, dest, **kwargs)

    @property  # type: ignore[override]
    def help(self) -> str:
        return "a parameter of the damper model in SI units (repeatable); names per model: " + (
            "; ".join(
                f"{name}: {', '.join(p for p in cls.parameter_names() if p != 'adjustable_damping')}"
                for name, cls in _models().items()
                if len(cls.parameter_names()) > 1 or name != "linear"
            )
        )

    @help.setter
    def help(self, value) -> None:  # argparse assigns it; the text above is what shows
        pass

    def __call__(self, parser, namespace, values, option_string=None):
        items = list(getattr(namespace, self.dest, None) or [])
        items.append(values)
        setattr(namespace, self.dest, items)


def add_damper_options(parser: argparse.ArgumentParser) -> None:
    """Add the damper-model group to ``parser``."""
    g = parser.add_argument_group("damper model (delaysusp.model.dampers)")
    g.add_argument(
        "--damper-model",
        choices=_ModelNames(),
        default="linear",
        help="force model of the delayed adjustable damper (default: %(default)s, the paper's "
        "c_r v(t - tau)); saturated needs --force-limit",
    )
    g.add_argument(
        "--force-limit",
        type=_force_limit,
        default=None,
        metavar="N",
        help="largest damper force F_max [N] of --damper-model saturated",
    )
    g.add_argument(
        "--delay-on",
        choices=("force", "command"),
        default="force",
        help="where tau acts: the damper's force (its inputs of t - tau; default) or only "
        "its command (mechanics on the current motion)",
    )
    g.add_argument(
        "--damper-param",
        type=_param,
        action=_ParamAction,
        metavar="NAME=VALUE",
    )


def damper_selected(args: argparse.Namespace) -> bool:
    """Whether the damper options ask for anything but the paper's linear delayed damper."""
    return (
        getattr(args, "damper_model", "linear") != "linear"
        or getattr(args, "delay_on", "force") != "force"
        or bool(getattr(args, "damper_param", []))
        or getattr(args, "force_limit", None) is not None
    )


def refuse_damper_for_system(args: argparse.Namespace, system) -> None:
    """Refuse the damper options with a ``--model`` system (they model the quarter car's damper).

    Raises
    ------
    CliError
        A damper option is given and ``system`` (the ``--model`` system) is not ``None``.
    """
    if system is not None and damper_selected(args):
        raise CliError(
            "--damper-model/--delay-on/--damper-param/--force-limit model the quarter car's "
            "damper; they do not apply to a --model system"
        )


def damper_from_args(args: argparse.Namespace, car: QuarterCar) -> Damper:
    """The damper of the options; the linear family takes ``c_r`` from ``car``.

    Raises
    ------
    CliError
        A parameter the model does not have, a value out of range, a
        ``--force-limit`` without the saturated model or the model without it.
    """
    model = args.damper_model
    params = dict(args.damper_param)
    if args.force_limit is not None:
        if model != "saturated":
            raise CliError(
                f"--force-limit applies to --damper-model saturated, not {model} "
                "(set that model's limits with --damper-param NAME=VALUE)"
            )
        params["force_limit"] = args.force_limit
    elif model == "saturated" and "force_limit" not in params:
        raise CliError("--damper-model saturated needs --force-limit N (the largest force, > 0)")
    if "adjustable_damping" in params:
        raise CliError(
            "set the adjustable damping with --cr, not --damper-param adjustable_damping"
        )
    from ..model.dampers import make_damper

    try:
        return make_damper(model, car, **params)
    except ValueError as exc:
        msg = str(exc).replace("force_limit", "--force-limit")
        raise CliError(f"--damper-param: {msg}" if "force-limit" not in msg else msg) from None
