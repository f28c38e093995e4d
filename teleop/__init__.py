"""teleop: passivity-based decomposition for bilateral tele-operation of dissimilar arms."""

from teleop.errors import TeleopError
from teleop.robot import JointLimits, Robot, RobotState, TaskSpace

__all__ = ["JointLimits", "Robot", "RobotState", "TaskSpace", "TeleopError"]
__version__ = "0.1.0"
