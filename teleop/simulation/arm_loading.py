"""Load an arm of a pair config; a URDF or frame that is not found names its config key.

:func:`~teleop.robot.loading.load_robot` names the file or the frame it did not find; here the
message also names the key that gave it (``master.urdf``, ``slave.frame``) and where that came
from: the config's file, or ``the changes to`` it when ``--set`` or a flag gave the value
(:meth:`~teleop.configs.pair_config.PairConfig.origin`).
"""

from __future__ import annotations

from collections.abc import Callable

from teleop.configs.config_errors import where_note
from teleop.configs.config_model import ArmConfig
from teleop.errors import FrameNotFoundError, RobotModelError
from teleop.robot.loading import load_robot
from teleop.robot.robot import Robot

#: Where the value of a key came from (:meth:`PairConfig.origin`), for a message.
Origin = Callable[..., str]


def load_arm(section: ArmConfig, axes: str, arm: str, origin: Origin) -> Robot:
    """The arm of ``section`` with task axes ``axes``; a bad URDF or frame names its key.

    Args:
        section: The arm's table of the config (``config.model.master`` or ``.slave``).
        axes: The task-space axes (``task.axes``).
        arm: ``"master"`` or ``"slave"``: the table's key.
        origin: :meth:`PairConfig.origin` of the config.

    Raises:
        FrameNotFoundError: ``ARM.frame`` names no frame of the robot (the frames listed).
        RobotModelError: ``ARM.urdf`` names no file, shipped URDF or robot, or a bad file.
    """
    try:
        return load_robot(
            section.urdf,
            section.frame,
            axes,
            gravity=section.gravity,
            locked_joints=section.locked_joints,
        )
    except FrameNotFoundError as err:
        raise _named(err, f"{arm}.frame", origin) from None
    except RobotModelError as err:
        raise _named(err, f"{arm}.urdf", origin) from None


def _named(err: Exception, key: str, origin: Origin) -> Exception:
    """``err`` of the same type, its message prefixed by ``key`` and followed by its origin."""
    return type(err)(f"{key}: {err}{where_note(origin(key))}")
