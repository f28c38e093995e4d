"""The project's exception types: one root, one subclass per kind of bad input."""

from __future__ import annotations

from collections.abc import Iterable


class TeleopError(Exception):
    """Root of every error teleop raises on purpose; the CLI prints it as one line."""


class RobotModelError(TeleopError):
    """A URDF that is missing, malformed, or that Pinocchio cannot load."""


class FrameNotFoundError(TeleopError):
    """A frame name that the robot model does not hold."""


class TaskSpaceError(TeleopError):
    """A task-space specification that is not a valid axis set."""


class DimensionError(TeleopError):
    """A vector of the wrong length (a joint configuration, a gain, ...)."""


class NonFiniteStateError(TeleopError):
    """A joint state (q, v) holding a NaN or an infinity."""


class ConfigError(TeleopError):
    """A pair config with an unknown key, a bad value or a missing entry."""


class WriteError(TeleopError):
    """A run's outputs could not be written in whole; the message names where they are kept."""


def listing(names: Iterable[str], limit: int = 40) -> str:
    """Format valid alternatives for an error message: ``'a', 'b', 'c'``.

    Args:
        names: The valid alternatives.
        limit: How many to show before eliding the rest.
    """
    names = list(names)
    shown = ", ".join(repr(n) for n in names[:limit])
    if len(names) > limit:
        shown += f", ... ({len(names) - limit} more)"
    return shown
