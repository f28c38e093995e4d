"""One arm on Pinocchio: model, data, task space, limits.

``robot_model`` (what the arm is), ``robot`` (its state update and dynamics),
``robot_builder`` (URDF -> Robot: locking, mimic twin), ``urdf_loading`` and
``urdf_checks`` (finding, vetting and loading URDFs), ``loading`` (a robot from what a user
types).
"""

from teleop.robot.joint_limits import JointLimits
from teleop.robot.robot import Robot
from teleop.robot.robot_builder import build_robot
from teleop.robot.robot_model import RobotModel
from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import TaskSpace

__all__ = ["JointLimits", "Robot", "RobotModel", "RobotState", "TaskSpace", "build_robot"]
