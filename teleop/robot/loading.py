"""Load a robot from whatever a user types: a file, a shipped URDF or an example-robot-data name."""

from __future__ import annotations

from pathlib import Path

from teleop.catalog import example_robot_data_names
from teleop.errors import RobotModelError, listing
from teleop.extras import installed
from teleop.robot.robot import Robot
from teleop.robot.task_space import TaskSpace
from teleop.robot.urdf_loading import (
    build_model,
    check_urdf,
    default_frame,
    packaged_urdfs,
    resolve_urdf_path,
)
from teleop.user_files import is_file


def load_robot(
    spec: str | Path,
    frame: str | None = None,
    task: str | TaskSpace = "xyz",
    *,
    gravity: bool = True,
    locked_joints=None,
) -> Robot:
    """Load a robot from a URDF path, a shipped URDF name, or an example-robot-data name.

    Args:
        spec: ``path/to/arm.urdf``, ``"planar_3r"`` (shipped) or ``"panda"``
            (example-robot-data).
        frame: End-effector frame; default ``"ee"`` when the model has it, else its
            last frame.
        task: Task-space axes.
        gravity: ``False`` zeroes the model's gravity.
        locked_joints: As in :meth:`Robot.from_urdf` (None: joints off the frame's path).

    Raises:
        RobotModelError: the spec names no file, shipped URDF or example-robot-data robot.
    """
    text = str(spec)
    named_file = is_file(Path(text).expanduser()) or text.endswith(".urdf")
    if named_file or text in packaged_urdfs():
        if frame is None:
            frame = default_frame(build_model(check_urdf(resolve_urdf_path(text)), mimic=False))
        return Robot.from_urdf(
            text, frame=frame, task=task, gravity=gravity, locked_joints=locked_joints
        )
    if text in example_robot_data_names():
        return Robot.from_example_robot_data(
            text, frame=frame, task=task, gravity=gravity, locked_joints=locked_joints
        )
    others = (
        f"not an example-robot-data robot ({listing(example_robot_data_names(), 12)})"
        if installed("robots")
        else "example-robot-data's robots (panda, ur5, ...) need the 'robots' extra: "
        "pip install 'teleop[robots]'"
    )
    raise RobotModelError(
        f"no robot {text!r}: not a file, not a shipped URDF ({listing(packaged_urdfs())}); {others}"
    )
