"""Build a :class:`Robot` from a URDF: lock joints, couple mimic joints, check the result.

A URDF is checked (XML, structure, the physical checks of :mod:`teleop.robot.urdf_checks`)
before Pinocchio loads it. The joints that do not move the end-effector frame are locked
by default. Mimic joints whose joints both survive the locking are coupled: the robot's
model holds them as Pinocchio mimic joints and its dynamics run on an independent-joint
twin (:class:`MimicExpansion`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from teleop.errors import RobotModelError, listing
from teleop.robot.mimic_expansion import MimicExpansion
from teleop.robot.robot import Robot
from teleop.robot.robot_model import frame_index
from teleop.robot.task_space import TaskSpace
from teleop.robot.urdf_checks import check_moving_mass
from teleop.robot.urdf_loading import (
    UrdfSource,
    build_model,
    check_urdf,
    default_frame,
    example_robot_data_source,
    mesh_dirs,
    resolve_urdf_path,
)


def robot_from_urdf(
    path: str | Path,
    frame: str = "ee",
    task: str | TaskSpace = "xy",
    *,
    locked_joints: Sequence[str] | None = None,
    gravity: bool = True,
    name: str | None = None,
) -> Robot:
    """Load a robot from a URDF file, or from the name of a URDF teleop ships.

    Args:
        path: A ``.urdf`` path, or a shipped name such as ``"planar_3r"``.
        frame: End-effector frame name.
        task: Task-space axes, e.g. ``"xy"`` or ``"xyz"``.
        locked_joints: Joints to lock at zero. ``None`` locks the joints that do not
            move ``frame`` (grippers, other branches); ``[]`` locks none.
        gravity: ``False`` zeroes the model's gravity.
        name: Short name (default: the URDF's robot name).

    Raises:
        RobotModelError: missing, malformed, unloadable or physically invalid URDF.
        FrameNotFoundError: ``frame`` is not in the model (the message lists frames).
        TaskSpaceError: ``task`` is not a valid axis set.
    """
    file = resolve_urdf_path(path)
    source = check_urdf(file, package_dirs=mesh_dirs(file))
    return build_robot(source, frame, task, locked_joints=locked_joints, gravity=gravity, name=name)


def robot_from_example_robot_data(
    name: str,
    frame: str | None = None,
    task: str | TaskSpace = "xyz",
    *,
    locked_joints: Sequence[str] | None = None,
    gravity: bool = True,
) -> Robot:
    """Load a robot shipped by ``example-robot-data`` (``"panda"``, ``"ur5"``, ...).

    Args:
        name: The robot's name in example-robot-data.
        frame: End-effector frame (default: one named like a TCP or tool, else the last).
        task: Task-space axes.
        locked_joints: As in :func:`robot_from_urdf`; by default a Panda's fingers are locked.
        gravity: ``False`` zeroes the model's gravity.
    """
    source = example_robot_data_source(name)
    if frame is None:
        frame = default_frame(build_model(source, mimic=False))
    return build_robot(source, frame, task, locked_joints=locked_joints, gravity=gravity, name=name)


def build_robot(
    source: UrdfSource,
    frame: str,
    task: str | TaskSpace,
    *,
    locked_joints: Sequence[str] | None = None,
    gravity: bool = True,
    name: str | None = None,
) -> Robot:
    """The robot of a checked URDF source: joints locked, mimics coupled, masses checked.

    Raises:
        RobotModelError: a joint to lock is not in the model, or a degree of freedom moves
            no mass.
        FrameNotFoundError: ``frame`` is not in the model.
    """
    twin = build_model(source, mimic=False)
    frame_index(twin, frame)
    task = TaskSpace.parse(task)
    lock = joints_off_path(twin, frame) if locked_joints is None else list(locked_joints)
    lock += [m.joint for m in source.mimics if m.mimicked in lock and m.joint not in lock]
    _check_some_joint_moves(twin, frame, lock)
    if lock:
        twin = lock_joints(twin, lock)
    mimics = tuple(
        m for m in source.mimics if twin.existJointName(m.joint) and twin.existJointName(m.mimicked)
    )
    model, expansion = twin, None
    if mimics:
        model = build_model(source, mimic=True)
        lock = [n for n in lock if model.existJointName(n)]
        model = lock_joints(model, lock) if lock else model
        expansion = MimicExpansion(model, twin, mimics)
    if not gravity:
        for m in {id(model): model, id(twin): twin}.values():
            m.gravity.linear[:] = 0.0
    names = _dof_names(model)
    G = None if expansion is None else expansion.G
    check_moving_mass(twin, G, names, str(source.path))
    reference = reference_configuration(model, source.reference_q)
    return Robot(
        model, frame, task, source=source, twin=expansion, name=name, reference_q=reference
    )


def _check_some_joint_moves(model: pin.Model, frame: str, lock: list[str]) -> None:
    """Refuse a robot whose every joint is locked: nothing would move ``frame``."""
    free = [model.names[j] for j in range(1, model.njoints) if model.joints[j].nv > 0]
    if not set(free) - set(lock):
        moving = [f.name for f in model.frames if f.parentJoint > 0]
        raise RobotModelError(
            f"no joint of robot {model.name!r} moves frame {frame!r} (joints locked: "
            f"{listing(lock, 8)}); choose a frame on a moving link: {listing(moving, 12)}"
        )


def _dof_names(model: pin.Model) -> list[str]:
    """The joint name of each degree of freedom, in v order."""
    names = [""] * model.nv
    for jid in range(1, model.njoints):
        joint = model.joints[jid]
        if joint.idx_v >= 0:
            for k in range(joint.nv):
                names[joint.idx_v + k] = model.names[jid]
    return names


def joints_off_path(model: pin.Model, frame: str) -> list[str]:
    """Joints that do not move ``frame``: not on its path to the root."""
    joint = model.frames[model.getFrameId(frame)].parentJoint
    on_path = set()
    while joint > 0:
        on_path.add(joint)
        joint = model.parents[joint]
    return [
        model.names[j]
        for j in range(1, model.njoints)
        if j not in on_path and model.joints[j].nv > 0
    ]


def lock_joints(model: pin.Model, names: Sequence[str]) -> pin.Model:
    """Reduce a model by locking the named joints at their neutral position.

    Raises:
        RobotModelError: a name that is not a joint of the model (the message lists them).
    """
    missing = [n for n in names if not model.existJointName(n)]
    if missing:
        raise RobotModelError(
            f"cannot lock joints {listing(missing)}: not in the model; "
            f"joints: {listing(model.names[1:])}"
        )
    ids = [model.getJointId(n) for n in names]
    try:
        return pin.buildReducedModel(model, ids, pin.neutral(model))
    except (RuntimeError, ValueError) as err:
        raise RobotModelError(f"cannot lock joints {listing(names)}: {err}") from None


def reference_configuration(model: pin.Model, by_joint: dict | None) -> np.ndarray:
    """A reference q from per-joint values (an SRDF posture), neutral elsewhere."""
    q = pin.neutral(model)
    for jid in range(1, model.njoints):
        values = (by_joint or {}).get(model.names[jid])
        joint = model.joints[jid]
        if values is not None and len(values) == joint.nq and joint.idx_q >= 0:
            q[joint.idx_q : joint.idx_q + joint.nq] = values
    return q
