"""Pair configs: a TOML file (or a shipped name) that says everything about a run."""

from __future__ import annotations

import copy
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import tomli_w

from teleop.errors import ConfigError, listing

REQUIRED = object()

ARM = {
    "urdf": REQUIRED,  # path, shipped URDF name, or example-robot-data name
    "frame": None,  # end-effector frame (default 'ee' or the model's last frame)
    "q0": None,  # initial q (default: away from singularities and joint limits)
    "gravity": True,
    "locked_joints": None,  # default: the joints that do not move the frame
    "base_xyz": [0.0, 0.0, 0.0],  # placement in the scene [m] (display only)
    "base_rpy": [0.0, 0.0, 0.0],  # [rad]
}

#: Every key a config may hold, with its default (REQUIRED: must be given). A None gain
#: is computed at start from a natural frequency and a damping ratio (see Scenario).
SCHEMA: dict[str, Any] = {
    "name": "custom",
    "mode": "consistent",
    "duration_s": 10.0,
    "settling_time_s": None,  # default: a quarter of the duration
    "control_rate_hz": 1000.0,
    "physics_rate_hz": 1000.0,
    "integrator": "rk4",  # or "semi_implicit" (real-time; see Simulator)
    "energy_limit_J": 1e3,
    "saturate_torques": True,
    "singular_threshold": 1e-2,  # [m/rad] smallest singular value before damping
    "task": {"axes": "xyz"},
    "master": dict(ARM),
    "slave": dict(ARM),
    "mapping": {
        "scale": 1.0,
        "rotation_rpy": [0.0, 0.0, 0.0],
        "offset": None,
        "anchoring": "relative",
    },
    "shape": {"kp": None, "kv": None, "natural_frequency_hz": 5.0, "damping_ratio": 1.0},
    "null_space": {
        "gain": None,
        "damping": None,
        "natural_frequency_hz": 1.0,
        "damping_ratio": 1.0,
        "tasks": [{"type": "joint_centering"}],
    },
    "observer": {"enabled": True, "kf": 200.0, "kl": 10.0},
    "walls": [],
    "operator": {
        "stiffness": None,
        "damping": None,
        "natural_frequency_hz": 0.5,
        "damping_ratio": 1.0,
        "rotational_stiffness": None,
        "rotational_damping": None,
        "origin": "start",
        "interpolation": "minjerk",
        "waypoints": None,  # default: a few centimetres around the start
        "csv": None,
        "clutch": [],  # [[press_s, release_s], ...]
    },
}
WALL_KEYS = ("faces", "stiffness", "damping")
TASK_KEYS = {
    "joint_difference": ("type", "joints", "weight"),
    "joint_reference": ("type", "q_ref", "weights", "weight"),
    "joint_limits": ("type", "weight"),
    "joint_centering": ("type", "weights", "weight"),
    "manipulability": ("type", "weight"),
}


@dataclass(frozen=True)
class PairConfig:
    """A validated config with every default filled in.

    Attributes:
        data: The resolved config as nested dicts (same layout as the TOML file).
        source: Where it came from (a path or a shipped name).
    """

    data: dict
    source: str = "<dict>"

    @classmethod
    def from_dict(cls, raw: dict, source: str = "<dict>") -> PairConfig:
        """Validate a config dict and fill in defaults.

        Raises:
            ConfigError: an unknown key (the message lists the valid ones) or a missing one.
        """
        return cls(_resolve(raw, SCHEMA, "config"), source)

    @classmethod
    def load(cls, name_or_path: str | Path) -> PairConfig:
        """Load a shipped config by name (``"paper"``) or a TOML file by path."""
        path = Path(name_or_path)
        shipped = shipped_configs()
        if not path.is_file():
            if str(name_or_path) not in shipped:
                raise ConfigError(
                    f"config {str(name_or_path)!r} is neither a TOML file nor a shipped config; "
                    f"shipped configs: {listing(shipped)}"
                )
            path = shipped[str(name_or_path)]
        try:
            raw = tomllib.loads(path.read_text())
        except tomllib.TOMLDecodeError as err:
            raise ConfigError(f"config {str(path)!r} is not valid TOML: {err}") from None
        return cls.from_dict(raw, str(path))

    def with_overrides(self, **overrides: Any) -> PairConfig:
        """A copy with top-level keys replaced (None values are ignored)."""
        data = copy.deepcopy(self.data)
        for key, value in overrides.items():
            if value is not None:
                if key not in SCHEMA:
                    raise ConfigError(f"unknown config key {key!r}; keys: {listing(SCHEMA)}")
                data[key] = value
        return PairConfig(data, self.source)

    def __getitem__(self, key: str) -> Any:
        return self.data[key]

    def to_toml(self) -> str:
        """The resolved config as TOML (None values left out), to repeat a run exactly."""
        return tomli_w.dumps(_drop_none(self.data))


def shipped_configs() -> dict[str, Path]:
    """Configs shipped with teleop, by name."""
    here = Path(__file__).resolve().parent
    return {p.stem: p for p in sorted(here.glob("*.toml"))}


def _resolve(raw: Any, schema: dict, where: str) -> dict:
    if not isinstance(raw, dict):
        raise ConfigError(f"{where} must be a table, got {type(raw).__name__}")
    unknown = [k for k in raw if k not in schema]
    if unknown:
        raise ConfigError(f"unknown key {unknown[0]!r} in {where}; valid keys: {listing(schema)}")
    out = {}
    for key, default in schema.items():
        if isinstance(default, dict):
            out[key] = _resolve(
                raw.get(key, {}), default, f"[{key}]" if where == "config" else f"{where}.{key}"
            )
        elif key in raw:
            out[key] = raw[key]
        elif default is REQUIRED:
            raise ConfigError(f"missing key {key!r} in {where}")
        else:
            out[key] = copy.deepcopy(default)
    if where == "config":
        _check_lists(out)
    return out


def _check_lists(cfg: dict) -> None:
    for k, wall in enumerate(cfg["walls"]):
        bad = [key for key in wall if key not in WALL_KEYS]
        if bad or "faces" not in wall or "stiffness" not in wall:
            raise ConfigError(
                f"walls[{k}]: keys {listing(wall)} invalid; a wall has {listing(WALL_KEYS)} "
                "('faces' and 'stiffness' required)"
            )
    for k, task in enumerate(cfg["null_space"]["tasks"]):
        kind = task.get("type")
        if kind not in TASK_KEYS:
            raise ConfigError(
                f"null_space.tasks[{k}]: type {kind!r} is not known; types: {listing(TASK_KEYS)}"
            )
        bad = [key for key in task if key not in TASK_KEYS[kind]]
        if bad:
            raise ConfigError(
                f"null_space.tasks[{k}]: unknown key {bad[0]!r}; valid: {listing(TASK_KEYS[kind])}"
            )


def _drop_none(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_drop_none(v) for v in value]
    return value
