"""teleop: passivity-based decomposition for bilateral tele-operation of dissimilar arms.

The arm's classes load on first use (``teleop.Robot``): importing the package, or the
command line's entry point, stays light until they are needed.
"""

from teleop.errors import TeleopError

__all__ = ["JointLimits", "Robot", "RobotState", "TaskSpace", "TeleopError"]
__version__ = "0.1.0"

_LAZY = {"JointLimits", "Robot", "RobotState", "TaskSpace"}


def __getattr__(name: str):
    """``teleop.Robot`` (the classes of :mod:`teleop.robot`) and ``teleop.<subpackage>``."""
    import importlib

    if name in _LAZY:
        return getattr(importlib.import_module("teleop.robot"), name)
    if not name.startswith("_"):
        try:
            return importlib.import_module(f"teleop.{name}")
        except ModuleNotFoundError as err:
            if err.name != f"teleop.{name}":
                raise
    raise AttributeError(f"module 'teleop' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | _LAZY)
