"""TOML configuration files: sections map onto the model and each command's options.

Example::

    [model]                       # QuarterCar fields, SI units
    sprung_mass = 350.0           # [kg]  (alias: m2)
    adjustable_damping = 1300.0   # [N*s/m]  (aliases: cr, c_r)

    [stability]                   # options of `delaysusp stability`
    tau_max = 0.5                 # [s]

File values override the defaults; command-line flags override the file.
``[model]`` keys are the names and aliases of :mod:`delaysusp.model.parameters`.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from ..model.parameters import CAR_PARAMETER_NAMES, canonical_parameter

__all__ = ["ConfigError", "load_config", "MODEL_KEYS"]

#: The ``[model]`` keys, canonical: the QuarterCar fields.
MODEL_KEYS = CAR_PARAMETER_NAMES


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
        name = _model_key(key)
        if name is None:
            allowed = ", ".join(MODEL_KEYS)
            raise ConfigError(f"config [model]: unknown key {key!r}; allowed: {allowed}")
        canonical[name] = value
    if model:
        out["model"] = canonical
    return out


def _model_key(key: str) -> str | None:
    """The QuarterCar field a ``[model]`` key names (``m2``, ``sprung-mass``), or None."""
    try:
        name = canonical_parameter(key)
    except ValueError:
        return None
    return name if name in MODEL_KEYS else None  # tau is not a model key
