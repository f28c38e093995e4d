"""Pair configs: a TOML file (or a shipped name) that says everything about a run."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import ValidationError

from teleop.catalog import shipped_configs
from teleop.configs.config_errors import config_error
from teleop.configs.config_model import PairConfigModel
from teleop.configs.config_paths import absolute_paths
from teleop.configs.overrides import with_changes
from teleop.errors import ConfigError, listing
from teleop.user_files import MiB, is_file, read_toml

#: Every key a config may hold, with its type, unit and range (see :mod:`config_model`).
SCHEMA = PairConfigModel
#: The most a config file may hold [bytes] (the shipped ones hold a few KiB).
CONFIG_LIMIT = 4 * MiB


@dataclass(frozen=True)
class PairConfig:
    """A validated config with every robot-independent default filled in.

    Gains and initial configurations left out (None) are resolved from the robots when a
    run is built (:func:`teleop.simulation.resolution.resolve`), into a new config.

    Attributes:
        data: The config as nested dicts (the TOML file's layout). Treat it as read-only:
            :meth:`with_overrides` makes changed copies, and :attr:`model` checks it again.
        source: Where it came from (a path or a shipped name).
        changed: The dotted keys given as changes (:meth:`with_overrides`: ``--set`` and
            the command line's flags), so that an error in one names the changes
            (:meth:`origin`).
    """

    data: dict
    source: str = "<dict>"
    changed: tuple[str, ...] = field(default=(), compare=False)

    @classmethod
    def from_dict(cls, raw: Any, source: str = "<dict>", base: Path | None = None) -> PairConfig:
        """Validate a config dict and fill in defaults.

        Args:
            raw: The config as nested dicts.
            source: Where it came from, for messages.
            base: The folder its relative paths (``urdf``, ``operator.csv``) are read
                from (None: the current folder); they are stored absolute
                (:mod:`teleop.configs.config_paths`).

        Raises:
            ConfigError: one line naming the key path, what it must be and the value
                given (``shape.kp[1] must be >= 0, got -5.0``), or an unknown key with the
                valid ones.
        """
        data = validate(raw, source).model_dump()
        return cls(absolute_paths(data, Path.cwd() if base is None else base), source)

    @classmethod
    def load(cls, name_or_path: str | Path) -> PairConfig:
        """Load a shipped config by name (``"paper"``) or a TOML file by path.

        Relative paths in the file are read from the file's folder. The file must be a
        regular file of at most :data:`CONFIG_LIMIT` bytes.
        """
        path = Path(name_or_path)
        shipped = shipped_configs()
        if not is_file(path):
            if str(name_or_path) not in shipped:
                raise ConfigError(
                    f"config {str(name_or_path)!r} is neither a TOML file nor a shipped config; "
                    f"shipped configs: {listing(shipped)}"
                )
            path = shipped[str(name_or_path)]
        raw = read_toml(path, f"config {str(path)!r}", CONFIG_LIMIT)
        return cls.from_dict(raw, str(path), base=path.parent)

    @property
    def model(self) -> PairConfigModel:
        """The typed, validated model of :attr:`data`."""
        return validate(self.data, self.source)

    def with_overrides(self, changes: dict[str, Any] | None = None, /, **top: Any) -> PairConfig:
        """A validated copy with keys replaced; None values are ignored.

        A relative path among the changes is read from the current folder (they come from
        the command line). The changed keys are remembered (:attr:`changed`).

        Args:
            changes: Dotted keys (``"shape.kp"``, ``"walls.0.stiffness"``) to values.
            **top: Top-level keys (``duration_s=5.0``), or dotted ones via ``**{...}``.

        Raises:
            ConfigError: an unknown key (listing the valid ones) or a bad value.
        """
        merged = {k: v for k, v in {**(changes or {}), **top}.items() if v is not None}
        changed = with_changes(self.data, merged)
        where = f"the changes to {self.source}" if merged else self.source  # (this one is valid)
        data = absolute_paths(validate(changed, where).model_dump(), Path.cwd())
        return PairConfig(data, self.source, self.changed + tuple(merged))

    def origin(self, *keys: str) -> str:
        """Where the values of ``keys`` came from, for a message: the changes, or the source.

        Args:
            *keys: Key paths as errors name them (``operator.waypoints[1]``, ``shape.kp``);
                the changes when any of them (or a table holding it) was changed.
        """
        for key in keys:
            parts = key.replace("[", ".").replace("]", "").split(".")
            for dotted in self.changed:
                given = dotted.split(".")
                n = min(len(given), len(parts))
                if given[:n] == parts[:n]:
                    return f"the changes to {self.source}"
        return self.source

    def with_origin(self, other: PairConfig) -> PairConfig:
        """This config with the changed keys of ``other`` (a config it was resolved from)."""
        return replace(self, changed=other.changed)

    def __getitem__(self, key: str) -> Any:
        return self.data[key]

    def to_toml(self) -> str:
        """The config as TOML (None values left out), to repeat a run exactly."""
        return tomli_w.dumps(_drop_none(self.data))


def validate(raw: Any, source: str = "<dict>") -> PairConfigModel:
    """The typed model of a config dict, or a one-line :class:`ConfigError`."""
    if not isinstance(raw, dict):
        raise ConfigError(f"a config must be a table, got {type(raw).__name__}")
    try:
        return PairConfigModel.model_validate(raw)
    except ValidationError as err:
        raise config_error(err, source) from None


def _drop_none(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_drop_none(v) for v in value]
    return value
