"""Task spaces: which coordinates of an end-effector frame the controller coordinates."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from teleop.errors import TaskSpaceError, listing

_AXES = "xyz"
POSITION_SPECS = ("x", "y", "z", "xy", "xz", "yz", "xyz")


@dataclass(frozen=True)
class TaskSpace:
    """World-aligned position axes of a frame, expressed in the robot's base frame.

    A task space ``"xy"`` keeps rows 0 and 1 of the frame's translation and of the
    linear part of its ``LOCAL_WORLD_ALIGNED`` Jacobian.

    Attributes:
        spec: The axis string, e.g. ``"xy"``.
        rows: Indices of the kept rows of a 6-D frame Jacobian (0-2 linear).
    """

    spec: str
    rows: tuple[int, ...]

    @classmethod
    def parse(cls, spec: str | TaskSpace) -> TaskSpace:
        """Build a task space from an axis string.

        Args:
            spec: One of ``"x"``, ``"y"``, ``"z"``, ``"xy"``, ``"xz"``, ``"yz"``, ``"xyz"``
                (axes in x, y, z order, each at most once).

        Raises:
            TaskSpaceError: the string is not a valid axis set.
        """
        if isinstance(spec, TaskSpace):
            return spec
        if not isinstance(spec, str) or spec.lower() not in POSITION_SPECS:
            raise TaskSpaceError(
                f"task {spec!r} is not a valid axis set; valid tasks: {listing(POSITION_SPECS)}"
            )
        spec = spec.lower()
        return cls(spec=spec, rows=tuple(_AXES.index(a) for a in spec))

    @property
    def dim(self) -> int:
        """Dimension m of the task space."""
        return len(self.rows)

    @property
    def labels(self) -> tuple[str, ...]:
        """One label per task coordinate, e.g. ``("x", "y")``."""
        return tuple(self.spec)

    def position(self, translation: np.ndarray) -> np.ndarray:
        """Task coordinates x [m] of a frame translation (3,) [m]."""
        return translation[list(self.rows)].copy()

    def select(self, jacobian6: np.ndarray) -> np.ndarray:
        """Task rows (m x nv) of a 6 x nv frame Jacobian (linear part first)."""
        return jacobian6[list(self.rows), :]
