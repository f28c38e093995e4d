"""Pair configs: a TOML file (or a shipped name) that says everything about a run."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import ValidationError

from teleop.configs.config_errors import config_error
from teleop.configs.config_model import PairConfigModel
from teleop.configs.overrides import with_changes
from teleop.errors import ConfigError, listing

#: Every key a config may hold, with its type, unit and range (see :mod:`config_model`).
SCHEMA = PairConfigModel


@dataclass(frozen=True)
class PairConfig:
    """A validated config with every robot-independent default filled in.

    Gains and initial configurations left out (None) are resolved from the robots when a
    run is built (:func:`teleop.simulation.resolution.resolve`), into a new config.

    Attributes:
        data: The config as nested dicts (the TOML file's layout). Treat it as read-only:
            :meth:`with_overrides` makes changed copies, and :attr:`model` checks it again.
        source: Where it came from (a path or a shipped name).
    """

    data: dict
    source: str = "<dict>"

    @classmethod
    def from_dict(cls, raw: Any, source: str = "<dict>") -> PairConfig:
        """Validate a config dict and fill in defaults.

        Raises:
            ConfigError: one line naming the key path, what it must be and the value
                given (``shape.kp[1] must be >= 0, got -5.0``), or an unknown key with the
                valid ones.
        """
        return cls(validate(raw, source).model_dump(), source)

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
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
            raise ConfigError(f"config {str(path)!r} is not valid TOML: {err}") from None
        except OSError as err:
            raise ConfigError(f"cannot read config {str(path)!r}: {err.strerror}") from None
        return cls.from_dict(raw, str(path))

    @property
    def model(self) -> PairConfigModel:
        """The typed, validated model of :attr:`data`."""
        return validate(self.data, self.source)

    def with_overrides(self, changes: dict[str, Any] | None = None, /, **top: Any) -> PairConfig:
        """A validated copy with keys replaced; None values are ignored.

        Args:
            changes: Dotted keys (``"shape.kp"``, ``"walls.0.stiffness"``) to values.
            **top: Top-level keys (``duration_s=5.0``), or dotted ones via ``**{...}``.

        Raises:
            ConfigError: an unknown key (listing the valid ones) or a bad value.
        """
        merged = {k: v for k, v in {**(changes or {}), **top}.items() if v is not None}
        changed = with_changes(self.data, merged)
        where = f"the changes to {self.source}" if merged else self.source  # (this one is valid)
        return PairConfig(validate(changed, where).model_dump(), self.source)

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


def shipped_configs() -> dict[str, Path]:
    """Configs shipped with teleop, by name."""
    here = Path(__file__).resolve().parent
    return {p.stem: p for p in sorted(here.glob("*.toml"))}


def _drop_none(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_drop_none(v) for v in value]
    return value
