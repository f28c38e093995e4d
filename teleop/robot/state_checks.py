"""The error for a joint state a robot refuses: wrong length, or not finite."""

from __future__ import annotations

import numpy as np

from teleop.errors import DimensionError, NonFiniteStateError, TeleopError, listing


def state_error(robot, q: np.ndarray | None, v: np.ndarray | None) -> TeleopError:
    """Why ``robot`` refuses (q, v), as one line with the way out (None: not given).

    Args:
        robot: The :class:`~teleop.robot.robot.Robot` (its nq, nv, name, joint names).
        q: Joint configuration as a float array, or None.
        v: Joint velocity as a float array, or None.
    """
    name = robot.name
    if q is not None and q.shape != (robot.nq,):
        if q.shape == (robot.nv,) and robot.nq != robot.nv:
            return DimensionError(
                f"{name}: q has {q.size} entries, expected nq = {robot.nq}; joint angles "
                f"(nv = {robot.nv}) convert with robot.configuration(angles)"
            )
        return DimensionError(
            f"{name}: q has {q.size} entries, expected nq = {robot.nq} "
            f"(joints: {listing(robot.joint_names)})"
        )
    if v is not None and v.shape != (robot.nv,):
        return DimensionError(f"{name}: v has {v.size} entries, expected nv = {robot.nv}")
    for label, x, unit in (("q", q, "rad or m"), ("v", v, "rad/s or m/s")):
        if x is not None and not np.all(np.isfinite(x)):
            bad = [int(k) for k in np.flatnonzero(~np.isfinite(x))]
            return NonFiniteStateError(
                f"{name}: {label} = {x} is not finite at entries {bad}; give finite joint "
                f"values [{unit}]"
            )
    return TeleopError(f"{name}: state (q = {q}, v = {v}) refused")
