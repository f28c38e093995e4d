"""teleop: passivity-based decomposition for bilateral tele-operation of dissimilar arms.

The arm's classes load on first use (``teleop.Robot``): importing the package, or the
command line's entry point, stays light until they are needed.
"""

from teleop.errors import TeleopError

__all__ = ["JointLimits", "Robot", "RobotState", "TaskSpace", "TeleopError"]
__version__ = "0.1.0"

_LAZY = {"JointLimits", "Robot", "RobotState", "TaskSpace"}


def __getattr__(name: str):
    """``teleop.Robot`` and the other classes of :mod:`teleop.robot`, imported on first use."""
    if name in _LAZY:
        import teleop.robot

        return getattr(teleop.robot, name)
    raise AttributeError(f"module 'teleop' has no attribute {name!r}")
