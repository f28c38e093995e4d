"""Task spaces: which coordinates of an end-effector frame the controller coordinates."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from teleop.errors import TaskSpaceError, listing

_AXES = "xyz"
POSITION_SPECS = ("x", "y", "z", "xy", "xz", "yz", "xyz")
POSE_SPEC = "pose"
TASK_SPECS = (*POSITION_SPECS, POSE_SPEC)


@dataclass(frozen=True)
class TaskSpace:
    """World-aligned position axes of a frame, or its full pose, in the robot's base frame.

    A task space ``"xy"`` keeps rows 0 and 1 of the frame's translation and of the
    linear part of its ``LOCAL_WORLD_ALIGNED`` Jacobian. ``"pose"`` keeps all six rows
    (linear velocity, then angular velocity in world axes); its orientation lives on SO(3)
    and its error is a log map (:func:`task_error`).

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
                (axes in x, y, z order, each at most once), or ``"pose"``.

        Raises:
            TaskSpaceError: the string is not a valid axis set.
        """
        if isinstance(spec, TaskSpace):
            return spec
        if not isinstance(spec, str) or spec.lower() not in TASK_SPECS:
            raise TaskSpaceError(
                f"task {spec!r} is not a valid axis set; valid tasks: {listing(TASK_SPECS)}"
            )
        spec = spec.lower()
        if spec == POSE_SPEC:
            return cls(spec=spec, rows=tuple(range(6)))
        return cls(spec=spec, rows=tuple(_AXES.index(a) for a in spec))

    @property
    def is_pose(self) -> bool:
        """Whether the task holds the frame's orientation too."""
        return self.spec == POSE_SPEC

    @property
    def position_rows(self) -> list[int]:
        """Rows of the translation that the task keeps (x, y, z indices)."""
        return [r for r in self.rows if r < 3]

    @property
    def dim(self) -> int:
        """Dimension m of the task space."""
        return len(self.rows)

    @property
    def labels(self) -> tuple[str, ...]:
        """One label per task coordinate, e.g. ``("x", "y")``."""
        return ("x", "y", "z", "rx", "ry", "rz") if self.is_pose else tuple(self.spec)


def task_error(
    x1: np.ndarray, R1: np.ndarray | None, x2: np.ndarray, R2: np.ndarray | None
) -> np.ndarray:
    """Coordination error x1 - x2 (m,); for a pose, [p1 - p2 [m], log(R1 R2^T) [rad]].

    The orientation part e = log(R1 R2^T) is expressed in world axes. Since R1 R2^T leaves
    its own axis e fixed, the rate of V = 1/2 k |e|^2 is k e^T (w1 - w2) exactly, so a
    spring -k e on the shape velocity w1 - w2 stores V and the shape system stays passive.
    """
    if R1 is None:
        return x1 - x2
    return np.concatenate([x1 - x2, pin.log3(R1 @ R2.T)])
