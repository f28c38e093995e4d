"""The path-valued keys of a pair config, made absolute once, where the config is read.

A relative path in a config file means a file next to that config (as in other robotics
tools); a relative path on the command line (``--slave arm.urdf``, ``--set operator.csv=p.csv``)
or in a dict built in Python means one in the current folder. Both are made absolute when
the config is read, so the ``config.toml`` a run writes names the same files from wherever
it is read again (``teleop replay``, ``teleop run RUN/config.toml``). A relative path that
names no file next to the config but one in the current folder is read from there: run
folders and configs written before paths were read from the config's folder named them so.

A URDF key may also hold a name (a shipped URDF such as ``"planar_3r"`` or an
example-robot-data robot such as ``"panda"``): it is a path only when it looks like one
(it ends in ``.urdf``, holds a folder separator or starts with ``~``) or names an existing
file, the order :func:`teleop.robot.loading.load_robot` tries. Names are kept as given.
"""

from __future__ import annotations

import copy
import os
from pathlib import Path

from teleop.user_files import is_file

#: The keys whose values name files: (section, key, always a path).
PATH_KEYS = (("master", "urdf", False), ("slave", "urdf", False), ("operator", "csv", True))


def absolute_paths(data: dict, base: Path) -> dict:
    """A copy of a config dict with every relative path-valued key made absolute.

    Args:
        data: The config as nested dicts (validated: the keys hold strings or None).
        base: The folder relative paths are read from (the config file's, or the current).
    """
    out = copy.deepcopy(data)
    for section, key, _ in PATH_KEYS:
        table = out.get(section)
        if isinstance(table, dict) and isinstance(table.get(key), str):
            table[key] = absolute_path_at(f"{section}.{key}", table[key], base)
    return out


def absolute_path_at(dotted: str, value, base: Path):
    """``value`` of the dotted key ``dotted``, absolute if the key names a file and it is a path.

    Args:
        dotted: The key (``"slave.urdf"``); keys that name no file keep their value.
        value: Its value (a name such as ``"panda"`` is kept).
        base: The folder a relative path is read from.
    """
    for section, key, always in PATH_KEYS:
        if dotted == f"{section}.{key}" and isinstance(value, str):
            return str(_absolute(value, base)) if always or _looks_like_path(value, base) else value
    return value


def _looks_like_path(value: str, base: Path) -> bool:
    seps = {os.sep, "/"} | ({os.altsep} if os.altsep else set())
    if value.endswith(".urdf") or value.startswith("~") or any(s in value for s in seps):
        return True
    return is_file(base / value)


def _absolute(value: str, base: Path) -> Path:
    path = Path(value).expanduser()
    if path.is_absolute():
        return Path(os.path.normpath(path))
    beside = Path(os.path.normpath(base.absolute() / path))
    if not os.path.exists(beside) and os.path.exists(path):  # from the current folder, as before
        return Path(os.path.normpath(path.absolute()))
    return beside
