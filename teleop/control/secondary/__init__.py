"""Secondary tasks for the slave's spare degrees of freedom, eq. (38)."""

from teleop.control.secondary.function_task import FunctionTask
from teleop.control.secondary.joint_difference import JointDifferenceTask
from teleop.control.secondary.joint_limit import JointLimitTask
from teleop.control.secondary.joint_reference import JointReferenceTask
from teleop.control.secondary.manipulability import ManipulabilityTask
from teleop.control.secondary.secondary_task import SecondaryTask, WeightedSum

__all__ = [
    "FunctionTask",
    "JointDifferenceTask",
    "JointLimitTask",
    "JointReferenceTask",
    "ManipulabilityTask",
    "SecondaryTask",
    "WeightedSum",
]
