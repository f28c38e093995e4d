"""Manipulability: move the slave's spare joints away from singular configurations."""

from __future__ import annotations

import numpy as np

from teleop.control.secondary.function_task import FunctionTask
from teleop.robot.robot import Robot


class ManipulabilityTask(FunctionTask):
    """g(q) = -sqrt(det(J J^T)) [m^m], lowered to raise Yoshikawa's manipulability.

    The gradient comes from central differences of the task Jacobian.

    Args:
        robot: The slave whose task Jacobian is used.
    """

    def __init__(self, robot: Robot, step: float = 1e-6):
        super().__init__(self._negative_manipulability, step=step, name="manipulability")
        self.robot = robot

    def _negative_manipulability(self, q: np.ndarray) -> float:
        robot = self.robot
        J = robot.task_jacobian(q if robot.nq == robot.nv else robot.configuration(q))
        return -float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))
