"""A sweep spec: a base config, fixed overrides and axes over dotted keys, from TOML.

```toml
base = "paper_delayed"            # a shipped config, a TOML file (beside the spec) or a table
duration_s = 10.0                 # any other top-level key: a fixed override (dotted keys too)
[axes]                            # the same keys as ``teleop run --set``
"link.delay_ms" = [0, 10, 25]     # a list: the values of a full grid
"shape.damping_ratio" = { min = 0.3, max = 2.0, log = true }  # a range: with ``samples``
[plot]                            # optional: which axes the maps show (see teleop.sweep.maps)
x = "link.delay_ms"
```

Without ``samples`` the points are the full grid of the list axes (the last axis varies
fastest). With ``samples = N`` (and ``seed``) there are N random points: a range axis is
drawn uniformly (log-uniformly with ``log = true``) in [min, max], a list axis picks one of
its values.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from teleop.catalog import shipped_sweeps
from teleop.configs.config_paths import absolute_paths
from teleop.configs.config_types import plain_name
from teleop.errors import ConfigError, listing
from teleop.sweep.spec_paths import RESERVED, with_absolute_paths
from teleop.user_files import MiB, is_file, read_toml, resolved

MAX_POINTS = 100_000  # points of one sweep at most (each one a run folder)
PLOT_KEYS = ("x", "y", "by", "metric")
#: The most a spec file (and a sweep folder's ``sweep.toml``) may hold [bytes].
SPEC_LIMIT = 16 * MiB


@dataclass(frozen=True)
class Axis:
    """One swept key: a list of values (grid) or a range (random samples).

    Attributes:
        key: The dotted config key (``"link.delay_ms"``).
        values: The grid values (None for a range).
        low, high: The range's bounds (in the key's unit).
        log: Draw log-uniformly in [low, high].
    """

    key: str
    values: tuple | None = None
    low: float | None = None
    high: float | None = None
    log: bool = False

    def draw(self, rng: np.random.Generator) -> Any:
        """One random value of this axis."""
        if self.values is not None:
            return self.values[int(rng.integers(len(self.values)))]
        if self.log:
            return float(np.exp(rng.uniform(np.log(self.low), np.log(self.high))))
        return float(rng.uniform(self.low, self.high))


@dataclass(frozen=True)
class SweepSpec:
    """A parsed spec (see the module docstring).

    Attributes:
        name: The sweep's name (default: the spec file's stem).
        base: A shipped config name, a TOML path, or a config table.
        overrides: Fixed dotted keys to values, applied to the base before the axes.
        axes: The swept keys, in the spec's order.
        samples: Number of random points (None: the full grid).
        seed: Seed of the random points.
        plot: The ``[plot]`` table (``x``, ``y``, ``by``, ``metric``).
        raw: The spec as read (repeated into ``sweep.toml``).
        source: The spec's file (or ``"<dict>"``).
    """

    name: str
    base: str | dict
    overrides: dict[str, Any]
    axes: tuple[Axis, ...]
    samples: int | None = None
    seed: int = 0
    plot: dict[str, str] = field(default_factory=dict)
    raw: dict = field(default_factory=dict)
    source: str = "<dict>"

    @classmethod
    def load(cls, name_or_path: str | Path) -> SweepSpec:
        """Read a spec file, or a shipped spec by name (``teleop/configs/sweeps/NAME.toml``)."""
        path = Path(name_or_path)
        if not is_file(path):
            shipped = shipped_sweeps()
            if str(name_or_path) not in shipped:
                raise ConfigError(
                    f"sweep spec {str(name_or_path)!r} is neither a TOML file nor a shipped "
                    f"sweep; shipped sweeps: {listing(shipped)}"
                )
            path = shipped[str(name_or_path)]
        raw = read_toml(path, f"sweep spec {str(path)!r}", SPEC_LIMIT)
        return cls.from_dict(raw, str(path), default_name=path.stem)

    @classmethod
    def from_dict(cls, raw: dict, source: str = "<dict>", default_name: str = "sweep") -> SweepSpec:
        """Check a spec table; a bad entry is one line naming the spec and the key."""
        where = f"sweep spec {source!r}"
        base = raw.get("base")
        if not isinstance(base, str | dict):
            raise ConfigError(f"{where}: give base = a shipped config name, a TOML file or a table")
        if isinstance(base, str) and source != "<dict>" and not Path(base).is_absolute():
            beside = Path(source).parent / base
            base = str(beside) if is_file(beside) else base
        folder = spec_folder(source)
        if isinstance(base, dict):
            base = absolute_paths(base, folder)
        raw = with_absolute_paths(raw, folder)  # kept so: DIR/sweep.toml names the same files
        swept = _once(_flatten(raw.get("axes", {}), axes=True), "axis", where)
        axes = tuple(_axis(k, v, where) for k, v in swept)
        if not axes:
            raise ConfigError(f'{where}: no [axes]; give e.g. "link.delay_ms" = [0, 10, 50]')
        samples, seed = raw.get("samples"), raw.get("seed", 0)
        if samples is not None and (not _integer(samples) or samples < 1):
            raise ConfigError(f"{where}: samples must be a positive integer, got {samples!r}")
        if not _integer(seed) or seed < 0:
            raise ConfigError(f"{where}: seed must be an integer >= 0, got {seed!r}; e.g. seed = 0")
        if samples is None and any(a.values is None for a in axes):
            ranged = next(a.key for a in axes if a.values is None)
            raise ConfigError(
                f"{where}: axis {ranged!r} is a range {{min, max}}: give samples = N "
                "(random points) or a list of values (a grid)"
            )
        count = samples if samples is not None else math.prod(len(a.values) for a in axes)
        if count > MAX_POINTS:
            raise ConfigError(
                f"{where}: {count} points is more than {MAX_POINTS}; split the sweep, or "
                "give fewer samples or grid values"
            )
        fixed = dict(
            _once(_flatten({k: v for k, v in raw.items() if k not in RESERVED}), "key", where)
        )
        both = next((a.key for a in axes if a.key in fixed), None)
        if both is not None:
            raise ConfigError(
                f"{where}: {both!r} is both a fixed key and an axis; give it once (an axis: "
                "the values it takes)"
            )
        return cls(
            name=_name(raw.get("name", default_name), where),
            base=base,
            overrides=fixed,
            axes=axes,
            samples=samples,
            seed=seed,
            plot=_plot(raw.get("plot", {}), where),
            raw=raw,
            source=source,
        )

    def points(self) -> list[dict[str, Any]]:
        """The axis values of every point, in order (grid: the last axis fastest)."""
        if self.samples is None:
            grids = [a.values for a in self.axes]
            return [dict(zip(self.keys, combo, strict=True)) for combo in itertools.product(*grids)]
        rng = np.random.default_rng(self.seed)
        return [{a.key: a.draw(rng) for a in self.axes} for _ in range(self.samples)]

    def table(self) -> dict:
        """The spec as ``DIR/sweep.toml`` repeats it: its name, and every file path absolute.

        A file base, a URDF or operator CSV among the fixed keys, the axes or an inline base
        table: read again from ``DIR`` (``--resume``), they name the same files.
        """
        return dict(self.raw) | {"name": self.name, "base": resolved_base(self.base)}

    @property
    def folder(self) -> Path:
        """The folder its relative file paths are read from (see :func:`spec_folder`)."""
        return spec_folder(self.source)

    @property
    def keys(self) -> tuple[str, ...]:
        """The swept keys, in the spec's order."""
        return tuple(a.key for a in self.axes)


def spec_folder(source: str) -> Path:
    """The spec file's folder (the current one for a spec given as a dict).

    A relative path in a spec (its base, a URDF or an operator CSV among its fixed keys, its
    axes or an inline base table) names a file next to the spec, as in a pair config.
    """
    return Path.cwd() if source == "<dict>" else Path(source).parent


def resolved_base(base: str | dict) -> str | dict:
    """A base that is a file as its absolute path; a shipped name or a table as it is."""
    if isinstance(base, str) and is_file(base):
        return str(resolved(base, f"base {base!r}"))
    return base


def _flatten(table: Any, prefix: str = "", axes: bool = False):
    """(dotted key, value) pairs of nested tables; a range table {min, max} is an axis value."""
    if not isinstance(table, dict):
        raise ConfigError(f"sweep spec: [{prefix or 'axes'}] must be a table, got {table!r}")
    for key, value in table.items():
        dotted = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, dict) and not (axes and {"min", "max"} & set(value)):
            yield from _flatten(value, dotted, axes)
        else:
            yield dotted, value


def _once(pairs, what: str, where: str) -> list[tuple[str, Any]]:
    """The (dotted key, value) pairs, each key once: a key given twice is refused.

    TOML takes ``"link.delay_ms" = [0, 10]`` beside ``[link] delay_ms = [25]`` (a quoted
    dotted key and a table): two spellings of one config key.

    Raises:
        ConfigError: the key, and the way out.
    """
    seen: dict[str, Any] = {}
    for key, value in pairs:
        if key in seen:
            raise ConfigError(
                f"{where}: {what} {key!r} is given twice (a quoted dotted key and a table spell "
                "the same key); give it once"
            )
        seen[key] = value
    return list(seen.items())


def _axis(key: str, value: Any, where: str) -> Axis:
    if isinstance(value, list):
        if not value:
            raise ConfigError(f"{where}: axis {key!r} has no values; give a non-empty list")
        return Axis(key, values=tuple(value))
    if isinstance(value, dict):
        unknown = sorted(set(value) - {"min", "max", "log"})
        low, high, log = value.get("min"), value.get("max"), value.get("log", False)
        numbers = all(isinstance(x, int | float) and not isinstance(x, bool) for x in (low, high))
        finite = numbers and math.isfinite(low) and math.isfinite(high)
        if unknown or not finite or not low <= high or not isinstance(log, bool):
            raise ConfigError(
                f"{where}: axis {key!r} = {value!r} is not a range; give {{min = a, max = b}} "
                "with finite numbers a <= b (and log = true or false)"
            )
        if log and low <= 0:
            raise ConfigError(f"{where}: axis {key!r}: a log range needs min > 0, got {low!r}")
        return Axis(key, low=float(low), high=float(high), log=log)
    raise ConfigError(
        f"{where}: axis {key!r} = {value!r}: give a list of values or a range {{min, max}}"
    )


def _integer(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _name(name: Any, where: str) -> str:
    """The sweep's name: a plain file name (it names a folder under ``sweeps/``)."""
    try:
        return plain_name(name) if isinstance(name, str) else plain_name("")
    except ValueError as err:  # the config model's check, as for a run's name
        raise ConfigError(f'{where}: name {name!r} {err}; give e.g. name = "my_sweep"') from None


def _plot(table: Any, where: str) -> dict[str, str]:
    if not isinstance(table, dict) or set(table) - set(PLOT_KEYS):
        raise ConfigError(f"{where}: [plot] takes the keys {listing(PLOT_KEYS)}, got {table!r}")
    return {k: str(v) for k, v in table.items()}
