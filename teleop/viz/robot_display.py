"""What a viewer shows of a robot: the URDF's full model, its visual meshes, their posture.

A :class:`~teleop.robot.robot.Robot` may have locked joints and mimic joints coupled; a
viewer draws the URDF's full model (every joint free) instead, posed from the robot's q.
Built from the robot's public API only.
"""

from __future__ import annotations

import weakref

import numpy as np
import pinocchio as pin

from teleop.errors import RobotModelError
from teleop.robot.robot import Robot
from teleop.robot.urdf_loading import build_model, urdfdom_messages

_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def display_models(robot: Robot) -> tuple[pin.Model, pin.GeometryModel]:
    """The URDF's full model (every joint free) and its visual geometry, built once per robot.

    Raises:
        RobotModelError: the robot has no URDF source, or its meshes cannot be loaded.
    """
    if robot not in _CACHE:
        source = robot.source
        if source is None:
            raise RobotModelError(f"{robot.name}: no URDF source to build visuals from")
        full = build_model(source, mimic=False)
        try:
            with urdfdom_messages(str(source.path)):
                visual = pin.buildGeomFromUrdf(
                    full,
                    str(source.path),
                    pin.GeometryType.VISUAL,
                    package_dirs=list(source.package_dirs),
                )
        except (RuntimeError, ValueError) as err:
            raise RobotModelError(f"cannot load the visual meshes of {robot.name}: {err}") from None
        _CACHE[robot] = (full, visual)
    return _CACHE[robot]


def display_q(robot: Robot, q: np.ndarray) -> np.ndarray:
    """The full model's configuration for the robot's q: locked joints at rest, mimics applied."""
    full, _ = display_models(robot)
    dyn = robot.dynamics_model
    qd = q if robot.twin is None else robot.twin.q(q)
    out = pin.neutral(full)
    for jid in range(1, dyn.njoints):
        src = dyn.joints[jid]
        dst = full.joints[full.getJointId(dyn.names[jid])]
        out[dst.idx_q : dst.idx_q + dst.nq] = qd[src.idx_q : src.idx_q + src.nq]
    return out
