"""A sweep's points, each config built and resolved before anything runs.

A point's id is its index and a digest of its config (``0003-1a2b3c4d``): a point folder
written by an earlier sweep is reused by ``--resume`` only if it was made from the same config.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any, NamedTuple

from teleop.configs.pair_config import PairConfig
from teleop.errors import ConfigError, TeleopError
from teleop.simulation.scenario import Scenario
from teleop.sweep.spec import SweepSpec


class Point(NamedTuple):
    """One point of a sweep.

    Attributes:
        index: Its position in the sweep.
        id: Its folder name under ``points/``.
        values: The axis values (dotted key -> value).
        config: The point's config (base, fixed overrides, axis values), validated.
    """

    index: int
    id: str
    values: dict[str, Any]
    config: PairConfig


def plan(spec: SweepSpec) -> list[Point]:
    """Every point of ``spec``, built and resolved (the robots loaded, the gains computed).

    Raises:
        TeleopError: one line naming the spec, the point's values and what is wrong.
    """
    where = f"sweep spec {spec.source!r}"
    try:
        base = _base(spec.base, spec.folder).with_overrides(spec.overrides)
    except TeleopError as err:
        name = _name(spec.base)
        raise ConfigError(f"{where}: base {name!r} with the fixed keys: {err}") from None
    points = []
    for index, values in enumerate(spec.points()):
        try:
            config = base.with_overrides(values)
            Scenario.from_config(config)  # resolution: q0 sizes, limits, computed gains
        except TeleopError as err:
            raise ConfigError(f"{where}: point {index} {_show(values)}: {err}") from None
        points.append(Point(index, point_id(index, config), values, config))
    return points


def point_id(index: int, config: PairConfig) -> str:
    """``NNNN-digest``: the index and the first 8 hex digits of the config's SHA-1."""
    digest = hashlib.sha1(config.to_toml().encode()).hexdigest()[:8]
    return f"{index:04d}-{digest}"


def _base(base: str | dict, folder: Path) -> PairConfig:
    if isinstance(base, dict):
        return PairConfig.from_dict(base, "<sweep base>", base=folder)
    return PairConfig.load(base)


def _name(base: str | dict) -> str:
    return base if isinstance(base, str) else "[base]"


def _show(values: dict[str, Any]) -> str:
    return "{" + ", ".join(f"{k} = {json.dumps(v)}" for k, v in values.items()) + "}"
