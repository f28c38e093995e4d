"""Dotted-key overrides of a config (``shape.kp``, ``walls.0.stiffness``) and ``--set``."""

from __future__ import annotations

import copy
import tomllib
import typing
from typing import Any

from pydantic import BaseModel

from teleop.configs.config_model import PairConfigModel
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


def with_changes(
    data: dict, changes: dict[str, Any], schema: type[BaseModel] | None = PairConfigModel
) -> dict:
    """A copy of ``data`` with each dotted key replaced (a number selects a list entry).

    A table left out (None, e.g. an optional ``[link]``) is created by a key inside it,
    with the schema's defaults, so that a key works as on a config that has the table
    (``link.tank.initial_J`` on a config without ``[link]``); the config model then checks
    the values.

    Args:
        data: The config as nested dicts.
        changes: Dotted keys to values.
        schema: The model of ``data`` (its sections name the valid keys of each table);
            None: only the keys already in ``data`` are known.

    Raises:
        ConfigError: a key that names no entry (the message lists the valid ones).
    """
    out = copy.deepcopy(data)
    free: set[int] = set()  # tables created without a model: any key may go into them
    for dotted, value in changes.items():
        *parents, last = dotted.split(".")
        node, section = out, schema
        for depth, part in enumerate(parents):
            sub = _sub_section(section, part)
            if isinstance(node, dict) and part in node and node[part] is None:
                node[part] = {} if sub is None else _defaults(sub)
                free |= {id(node[part])} if sub is None else set()
            node = _child(node, part, dotted, ".".join(parents[:depth]), section)
            section = sub
        known = isinstance(node, dict) and (id(node) in free or last in _fields(section))
        if not known:
            _child(node, last, dotted, ".".join(parents), section)  # the key must exist
        if isinstance(node, list):
            node[int(last)] = copy.deepcopy(value)
        else:
            node[last] = copy.deepcopy(value)
    return out


def _sections(annotation: Any) -> list[type[BaseModel]]:
    """The model classes an annotation holds (through Optional, Annotated, unions, lists)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    found: list[type[BaseModel]] = []
    for arg in typing.get_args(annotation):
        found += [s for s in _sections(arg) if s not in found]
    return found


def _sub_section(section: type[BaseModel] | None, part: str) -> type[BaseModel] | None:
    """The model of key ``part`` of ``section`` (or of its list's entries), if it is one."""
    field = None if section is None else section.model_fields.get(part)
    if field is None:
        return section if part.isdigit() else None  # a list entry keeps its entries' model
    found = _sections(field.annotation)
    return found[0] if len(found) == 1 else None  # a union of tables: checked by the model


def _fields(section: type[BaseModel] | None) -> list[str]:
    return [] if section is None else list(section.model_fields)


def _defaults(section: type[BaseModel]) -> dict:
    """A table of ``section`` holding every key that has a default (as dumped by the model)."""
    out = {}
    for name, field in section.model_fields.items():
        if not field.is_required():
            default = field.get_default(call_default_factory=True)
            out[name] = default.model_dump() if isinstance(default, BaseModel) else default
    return copy.deepcopy(out)


def _child(node: Any, part: str, dotted: str, where: str, section=None) -> Any:
    table = f"[{where}]" if where else "the config"
    if isinstance(node, dict):
        if part not in node:
            valid = _fields(section) or list(node)
            keys = f"valid keys: {listing(valid)}" if valid else "it has no keys"
            raise ConfigError(f"unknown config key {dotted!r}: no {part!r} in {table}; {keys}")
        return node[part]
    if isinstance(node, list):
        if not part.isdigit() or int(part) >= len(node):
            raise ConfigError(
                f"config key {dotted!r}: {part!r} is not an entry of {where}, which has "
                f"{len(node)} (indices from 0)"
            )
        return node[int(part)]
    raise ConfigError(f"config key {dotted!r}: {where} is a value, not a table")
