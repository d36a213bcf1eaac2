"""TOML configuration files: sections map onto the model and each command's options.

Example::

    [model]                       # QuarterCar fields, SI units
    sprung_mass = 350.0           # [kg]
    adjustable_damping = 1300.0   # [N*s/m]  (alias: cr)

    [stability]                   # options of `delaysusp stability`
    tau_max = 0.5                 # [s]

File values override the defaults; command-line flags override the file.
"""

from __future__ import annotations

import tomllib
from dataclasses import fields
from pathlib import Path
from typing import Any

from ..model.quarter_car import QuarterCar

__all__ = ["ConfigError", "load_config", "MODEL_KEYS", "MODEL_ALIASES"]

MODEL_KEYS = tuple(f.name for f in fields(QuarterCar))
#: Short names accepted in ``[model]`` for the paper's symbols.
MODEL_ALIASES = {
    "cr": "adjustable_damping",
    "c_r": "adjustable_damping",
    "m2": "sprung_mass",
    "m1": "unsprung_mass",
    "k2": "suspension_stiffness",
    "k1": "tire_stiffness",
    "c2": "base_damping",
}


class ConfigError(ValueError):
    """A configuration file that cannot be read or does not fit."""


def load_config(path: str | Path) -> dict[str, dict[str, Any]]:
    """Read a TOML file into ``{section: {key: value}}``; ``[model]`` keys canonicalised.

    Raises
    ------
    ConfigError
        Unreadable file, invalid TOML, non-table section or unknown model key.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"cannot read config file {str(path)!r}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise ConfigError(f"config file {str(path)!r} is not UTF-8 text") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"config file {str(path)!r} is not valid TOML: {exc}") from None
    out: dict[str, dict[str, Any]] = {}
    for section, table in data.items():
        if not isinstance(table, dict):
            raise ConfigError(
                f"config file {str(path)!r}: top-level key {section!r} must be a [section] table"
            )
        out[section] = dict(table)
    model = out.get("model", {})
    canonical: dict[str, Any] = {}
    for key, value in model.items():
        name = MODEL_ALIASES.get(key, key)
        if name not in MODEL_KEYS:
            allowed = ", ".join(MODEL_KEYS)
            raise ConfigError(f"config [model]: unknown key {key!r}; allowed: {allowed}")
        canonical[name] = value
    if model:
        out["model"] = canonical
    return out
