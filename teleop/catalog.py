"""What ships with teleop, found without importing anything heavy.

The shipped configs, sweep specs and URDFs (files in the package), and the names of the
robots example-robot-data ships with a URDF (the ``robots`` extra). ``teleop list`` reads
them all; it imports no numerical library, so the names of example-robot-data's robots are
kept in a small cache file per installed version (its loader imports Pinocchio).
"""

from __future__ import annotations

import json
import os
from importlib import metadata, resources
from pathlib import Path

from teleop.extras import installed

_PACKAGE = Path(__file__).resolve().parent


def shipped_configs() -> dict[str, Path]:
    """The configs shipped with teleop by name (``teleop/configs/NAME.toml``)."""
    return {p.stem: p for p in sorted((_PACKAGE / "configs").glob("*.toml"))}


def shipped_sweeps() -> dict[str, Path]:
    """The shipped sweep specs by name (``teleop/configs/sweeps/NAME.toml``)."""
    return {p.stem: p for p in sorted((_PACKAGE / "configs" / "sweeps").glob("*.toml"))}


def packaged_urdf_dir() -> Path:
    """Folder of the URDF files shipped with teleop (the repository's ``urdf/``)."""
    try:
        return Path(str(resources.files("teleop.urdf")))
    except ModuleNotFoundError:  # running from a source tree without install
        return _PACKAGE.parent / "urdf"


def packaged_urdfs() -> dict[str, Path]:
    """The shipped URDF files by name (file stem), e.g. ``"planar_3r"``."""
    return {p.stem: p for p in sorted(packaged_urdf_dir().glob("*.urdf"))}


def example_robot_data_names() -> list[str]:
    """Names of the robots example-robot-data ships with a URDF ([] without the extra)."""
    if not installed("robots"):
        return []
    cache = _names_cache()
    try:
        return json.loads(cache.read_text()) if cache is not None else _names()
    except (OSError, ValueError):
        names = _names()
    try:
        cache.parent.mkdir(parents=True, exist_ok=True)
        cache.write_text(json.dumps(names))
    except OSError:
        pass  # (no cache: the next listing imports the loader again)
    return names


def _names() -> list[str]:
    from example_robot_data.robots_loader import ROBOTS  # imports Pinocchio

    return sorted(name for name, loader in ROBOTS.items() if loader.urdf_filename)


def _names_cache() -> Path | None:
    """The cache file of the installed loader's version (None: no version to key it by)."""
    try:
        version = metadata.version("example-robot-data-loaders")
    except metadata.PackageNotFoundError:
        return None
    root = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return root / "teleop" / f"example-robot-data-{version}.json"
