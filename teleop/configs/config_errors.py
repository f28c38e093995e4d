"""Validation errors as one line: the key path, what it must be, and the value given.

``shape.kp[1] must be >= 0, got -5.0``; ``unknown key 'ki' in [shape]; valid keys: ...``.
"""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from teleop.configs.config_types import UNION_TAGS
from teleop.errors import ConfigError

#: Tags of the secondary-task union (its ``type`` values), dropped from key paths too.
TASK_TAGS = {"joint_difference", "joint_reference", "joint_centering", "joint_limits"}
TASK_TAGS |= {"manipulability"}

_NEEDS = {
    "greater_than_equal": "must be >= {ge:g}",
    "greater_than": "must be > {gt:g}",
    "less_than_equal": "must be <= {le:g}",
    "less_than": "must be < {lt:g}",
    "finite_number": "must be a finite number",
    "float_type": "must be a number",
    "int_type": "must be an integer",
    "bool_type": "must be true or false",
    "string_type": "must be a string",
    "string_too_short": "must not be empty",
    "list_type": "must be a list",
    "dict_type": "must be a table",
    "model_type": "must be a table",
    "model_attributes_type": "must be a table",
}


def key_path(loc: tuple, sub: str = "") -> str:
    """``('walls', 0, 'stiffness')`` as ``walls[0].stiffness``.

    Union tags are dropped: ours (``scalar``, ``vector``, task types) and pydantic's own
    member labels (``constrained-float``, ``list[...]``), which are not identifiers.
    """
    path = ""
    for part in loc:
        if isinstance(part, int):
            path += f"[{part}]"
        elif part.isidentifier() and part not in UNION_TAGS and part not in TASK_TAGS:
            path += f".{part}" if path else str(part)
    if sub:
        path += sub if sub.startswith("[") or not path else f".{sub}"
    return path


def show(value: Any, limit: int = 80) -> str:
    """A value as the user wrote it (TOML spelling of booleans), shortened."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, dict):
        text = "a table"
    else:
        text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def bad_value(path: str, need: str, value: Any, source: str = "<dict>") -> ConfigError:
    """The one-line error ``PATH NEED, got VALUE`` (with the config's source)."""
    return ConfigError(f"{path} {need}, got {show(value)}{where_note(source)}")


def config_error(err: ValidationError, source: str = "<dict>") -> ConfigError:
    """The most specific of pydantic's errors as a :class:`ConfigError` of one line.

    Of the errors (several for the members of a union) the one deepest in the config is
    reported: for ``[1.0, -2.0]`` against ``number | list[number]`` it is the entry's.
    """
    errors = err.errors(include_url=False)
    e = max(errors, key=lambda e: len(e["loc"]))
    kind, loc, ctx, value = e["type"], tuple(e["loc"]), e.get("ctx") or {}, e.get("input")
    section = key_path(loc)
    table = f"[{section}]" if section else "the config"
    if kind == "unknown_key":
        return ConfigError(f"unknown key {ctx['key']!r} in {table}; valid keys: {ctx['valid']}")
    if kind == "missing":
        parent = key_path(loc[:-1])
        where = f"[{parent}]" if parent else "the config"
        return ConfigError(f"missing key {loc[-1]!r} in {where}{where_note(source)}")
    if kind == "teleop":
        return bad_value(key_path(loc, ctx["sub"]), ctx["need"], ctx["value"], source)
    if kind == "union_tag_invalid":
        need = f"must be one of {ctx['expected_tags']}"
        return bad_value(f"{section}.type", need, ctx["tag"], source)
    if kind == "union_tag_not_found":
        return ConfigError(f"[{section}] needs a 'type' key{where_note(source)}")
    if kind in ("too_short", "too_long"):
        return bad_value(section, _length_need(kind, ctx, loc), value, source)
    if kind == "literal_error":
        return bad_value(section, f"must be one of {_choices(ctx['expected'])}", value, source)
    need = _NEEDS.get(kind)
    if need is None:
        need = f"is invalid ({e['msg']})"
    return bad_value(section, need.format(**ctx), value, source)


def _length_need(kind: str, ctx: dict, loc: tuple) -> str:
    if kind == "too_short":
        return f"must have at least {ctx['min_length']} entries"
    return f"must have at most {ctx['max_length']} entries"


def _choices(expected: str) -> str:
    """Pydantic's ``'a', 'b' or 'c'`` as ``'a', 'b', 'c'``."""
    return expected.replace(" or ", ", ")


def where_note(source: str) -> str:
    """`` (in SOURCE)`` for a message, or nothing for a config built in code (``<dict>``)."""
    return "" if source.startswith("<") else f" (in {source})"
