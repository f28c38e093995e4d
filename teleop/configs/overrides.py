"""Dotted-key overrides of a config (``shape.kp``, ``walls.0.stiffness``) and ``--set``."""

from __future__ import annotations

import copy
import tomllib
from typing import Any

from teleop.errors import ConfigError, listing


def parse_assignment(text: str) -> tuple[str, Any]:
    """``KEY=VALUE`` with a TOML value (``shape.kp=[8.0, 5.0]``, ``mode="paper"``).

    A value that is not TOML is taken as a string (``mode=paper``); the config model
    then checks its type, so ``saturate_torques=flase`` is refused, not read as true.
    """
    key, sep, value = text.partition("=")
    key, value = key.strip(), value.strip()
    if not sep or not key:
        raise ConfigError(f"--set {text!r} is not KEY=VALUE; e.g. --set shape.kp=[8.0,5.0]")
    try:
        return key, tomllib.loads(f"v = {value}")["v"]
    except tomllib.TOMLDecodeError:
        return key, value


def with_changes(data: dict, changes: dict[str, Any]) -> dict:
    """A copy of ``data`` with each dotted key replaced (a number selects a list entry).

    A table left out (None, e.g. an optional ``[link]``) is created by a key inside it;
    the config model then checks its keys.

    Raises:
        ConfigError: a key that names no entry (the message lists the valid ones).
    """
    out = copy.deepcopy(data)
    fresh: set[int] = set()  # tables created here: any key may go into them
    for dotted, value in changes.items():
        *parents, last = dotted.split(".")
        node, created = out, False
        for depth, part in enumerate(parents):
            if isinstance(node, dict) and part in node and node[part] is None:
                node[part], created = {}, True
                fresh.add(id(node[part]))
            node = _child(node, part, dotted, ".".join(parents[:depth]))
        if not created and id(node) not in fresh:
            _child(node, last, dotted, ".".join(parents))  # the key must exist already
        if isinstance(node, list):
            node[int(last)] = copy.deepcopy(value)
        else:
            node[last] = copy.deepcopy(value)
    return out


def _child(node: Any, part: str, dotted: str, where: str) -> Any:
    table = f"[{where}]" if where else "the config"
    if isinstance(node, dict):
        if part not in node:
            raise ConfigError(
                f"unknown config key {dotted!r}: no {part!r} in {table}; valid keys: "
                f"{listing(node)}"
            )
        return node[part]
    if isinstance(node, list):
        if not part.isdigit() or int(part) >= len(node):
            raise ConfigError(
                f"config key {dotted!r}: {part!r} is not an entry of {where}, which has "
                f"{len(node)} (indices from 0)"
            )
        return node[int(part)]
    raise ConfigError(f"config key {dotted!r}: {where} is a value, not a table")
