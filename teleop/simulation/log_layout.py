"""The column layout of a run's log: named groups with their sizes and units.

A run folder holds ``log.csv`` (a header row of column names, one row per control tick)
and, next to it, ``layout.json``, so that readers take the groups from the file instead
of inferring them from the widths of the columns::

    {"format": "teleop-log", "version": 1, "position_dim": 2,
     "groups": [{"name": "t", "size": 1, "unit": "s", "scalar": true},
                {"name": "q1", "size": 2, "unit": "rad"}, ...]}

A group of size n is the columns ``name_0 ... name_{n-1}``; a scalar group is the single
column ``name``. ``position_dim`` k is the number of position coordinates of the task:
the first k entries of ``x1``, ``x2``, ``xE`` are positions [m], the rest (pose tasks) the
rotation vector log R [rad]; ``f_e`` has k entries.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from teleop.errors import TeleopError
from teleop.user_files import read_json

LAYOUT_FILE = "layout.json"
LAYOUT_LIMIT = 1 << 20  # the most a layout file may hold [bytes] (teleop writes about 2 KiB)
FORMAT, VERSION = "teleop-log", 1
#: Prefix of a loose object's pose group (:func:`object_pose_groups`).
POSE_PREFIX = "pose_"


@dataclass(frozen=True)
class Group:
    """A named block of adjacent log columns.

    Attributes:
        name: The group's name (the column prefix).
        size: Number of columns.
        unit: SI unit of the entries.
        scalar: A single column named ``name`` (not ``name_0``).
    """

    name: str
    size: int
    unit: str
    scalar: bool = False

    @property
    def columns(self) -> list[str]:
        """The group's column names."""
        return [self.name] if self.scalar else [f"{self.name}_{i}" for i in range(self.size)]


@dataclass(frozen=True)
class LogLayout:
    """The groups of a log in column order, and the task's number of position coordinates.

    Attributes:
        groups: The groups, in column order.
        position_dim: k, the position coordinates of the task (see the module docstring).
    """

    groups: tuple[Group, ...]
    position_dim: int

    @cached_property
    def columns(self) -> list[str]:
        """All column names, in order."""
        return [c for g in self.groups for c in g.columns]

    @cached_property
    def _slices(self) -> dict[str, slice]:
        slices, start = {}, 0
        for g in self.groups:
            slices[g.name] = slice(start, start + g.size)
            start += g.size
        return slices

    @property
    def width(self) -> int:
        """Number of columns."""
        return len(self.columns)

    def slice(self, name: str) -> slice:
        """The columns of group ``name``."""
        try:
            return self._slices[name]
        except KeyError:
            raise TeleopError(
                f"the log has no group {name!r}; groups: {', '.join(self._slices)}"
            ) from None

    def size(self, name: str) -> int:
        """The number of columns of group ``name``."""
        s = self.slice(name)
        return s.stop - s.start

    def to_json(self) -> str:
        """The layout as ``layout.json`` text."""
        groups = [
            {"name": g.name, "size": g.size, "unit": g.unit}
            | ({"scalar": True} if g.scalar else {})
            for g in self.groups
        ]
        head = json.dumps({"format": FORMAT, "version": VERSION, "position_dim": self.position_dim})
        rows = ",\n".join(f"  {json.dumps(g)}" for g in groups)
        return f'{head[:-1]},\n "groups": [\n{rows}\n ]}}\n'  # one group per line

    def write(self, folder: str | Path) -> Path:
        """Write ``layout.json`` into ``folder``; return its path."""
        path = Path(folder) / LAYOUT_FILE
        path.write_text(self.to_json())
        return path

    @classmethod
    def read(cls, folder: str | Path) -> LogLayout:
        """The layout stored in ``folder``; one-line :class:`TeleopError` if missing or bad."""
        path = Path(folder) / LAYOUT_FILE
        if not path.is_file():
            raise TeleopError(
                f"{str(Path(folder))!r} holds no {LAYOUT_FILE} (a log written before the "
                "layout was stored with the run?); re-run 'teleop run' to write one"
            )
        doc = read_json(path, repr(str(path)), LAYOUT_LIMIT)
        try:
            if doc.get("format") != FORMAT or doc.get("version") != VERSION:
                raise ValueError(f"format {doc.get('format')!r} version {doc.get('version')!r}")
            groups = tuple(
                Group(str(g["name"]), int(g["size"]), str(g["unit"]), bool(g.get("scalar")))
                for g in doc["groups"]
            )
            return cls(groups, int(doc["position_dim"]))
        except (ValueError, KeyError, TypeError, AttributeError) as e:
            raise TeleopError(
                f"{str(path)!r} is not a {FORMAT} layout of version {VERSION} ({e}); "
                "re-run 'teleop run' to write one"
            ) from None


def log_layout(
    n1: int,
    n2: int,
    m: int,
    k: int | None = None,
    extra_scalars: tuple = (),
    extra_groups: tuple = (),
) -> LogLayout:
    """The layout of a pair with n1, n2 joints, task dimension m, k position coordinates.

    ``extra_scalars``: (name, unit) pairs of further scalar columns after ``W_env`` (the
    simulator's: the controller's works by term and the null-space tank, ``docs/energy.md``).
    ``extra_groups``: (name, size, unit, scalar) groups after them (a split run's link
    columns, ``docs/delay.md``; a MuJoCo slave's loose objects' poses ``pose_<name>``: position
    [m] and (w, x, y, z) quaternion, ``docs/mujoco.md``).

    ``x1``, ``x2`` are each arm's own task coordinates; ``xE`` the coordination error in
    the mapped coordinates; ``clutch``, ``saturated``, ``damped`` 0/1 flags of the tick;
    ``W_*`` the cumulative works int tau^T v dt of control, hand and environment.
    """
    k = m if k is None else k
    task = "m, rad" if m > k else "m"
    vectors = [
        ("q1", n1, "rad"),
        ("dq1", n1, "rad/s"),
        ("q2", n2, "rad"),
        ("dq2", n2, "rad/s"),
        ("x1", m, task),
        ("x2", m, task),
        ("tau1", n1, "N m"),
        ("tau2", n2, "N m"),
        ("tau_h", n1, "N m"),
        ("tau_h_hat", n1, "N m"),
        ("tau_e", n2, "N m"),
        ("f_e", k, "N"),
        ("xE", m, task),
    ]
    scalars = [("clutch", "1"), ("saturated", "1"), ("damped", "1")]
    scalars += [("E_kin", "J"), ("E_pot", "J"), ("W_ctrl", "J"), ("W_human", "J"), ("W_env", "J")]
    scalars += list(extra_scalars)
    groups = [Group("t", 1, "s", scalar=True)]
    groups += [Group(name, size, unit) for name, size, unit in vectors]
    groups += [Group(name, 1, unit, scalar=True) for name, unit in scalars]
    groups += [Group(*group) for group in extra_groups]
    return LogLayout(tuple(groups), k)


def object_pose_groups(names: Sequence[str]) -> tuple[tuple[str, int, str], ...]:
    """The pose groups of loose objects, (name, size, unit) for ``extra_groups``.

    One group ``pose_<name>`` of 7 columns per object, in ``names`` order (a MuJoCo plant's
    ``loose_objects``, whose ``object_poses()`` is the row): its position [m] in the slave's
    base frame, then its (w, x, y, z) unit quaternion (``docs/mujoco.md``). Written once for
    ``teleop run`` and the slave site of ``teleop site``.
    """
    return tuple((f"{POSE_PREFIX}{name}", 7, "m, 1") for name in names)
