"""A sweep spec's file paths, made absolute once, when it is parsed (as a pair config's).

A relative path in a spec (its base, a URDF or an operator CSV among its fixed keys, its axes
or an inline base table) names a file next to the spec; ``DIR/sweep.toml`` repeats them
absolute, so that ``--resume`` reads the same files from anywhere.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from teleop.configs.config_paths import absolute_path_at

#: The keys of a spec that are not config overrides.
RESERVED = ("name", "base", "axes", "samples", "seed", "plot")


def with_absolute_paths(raw: dict, folder: Path) -> dict:
    """A copy of a spec table whose fixed keys and axes name files by absolute paths."""
    out = dict(raw) | _absolute_table({k: v for k, v in raw.items() if k not in RESERVED}, folder)
    if isinstance(raw.get("axes"), dict):
        out["axes"] = _absolute_table(raw["axes"], folder, axes=True)
    return out


def _absolute_table(table: dict, folder: Path, prefix: str = "", axes: bool = False) -> dict:
    """A copy of nested spec tables with relative file paths read from ``folder`` (the spec's).

    The tables nest as :mod:`teleop.sweep.spec` reads them (with ``axes``: a range stays a
    value).
    """
    out = {}
    for key, value in table.items():
        dotted = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, dict) and not (axes and {"min", "max"} & set(value)):
            out[key] = _absolute_table(value, folder, dotted, axes)
        elif axes:
            out[key] = _absolute(dotted, value, folder)
        else:
            out[key] = absolute_path_at(dotted, value, folder)
    return out


def _absolute(key: str, value: Any, folder: Path) -> Any:
    """An axis's values with relative file paths read from ``folder`` (the spec's)."""
    if isinstance(value, list):
        return [absolute_path_at(key, v, folder) for v in value]
    return value
