"""One arm on Pinocchio: model, data, task space, limits."""

from teleop.robot.joint_limits import JointLimits
from teleop.robot.robot import Robot
from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import TaskSpace

__all__ = ["JointLimits", "Robot", "RobotState", "TaskSpace"]
