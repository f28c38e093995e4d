"""Manipulability: move the slave's spare joints away from singular configurations."""

from __future__ import annotations

import numpy as np

from teleop.control.secondary.secondary_task import SecondaryTask
from teleop.robot.robot import Robot


class ManipulabilityTask(SecondaryTask):
    """g(q) = -w(q), w = sqrt(det(J J^T)) [m^m], lowered to raise Yoshikawa's manipulability.

    The gradient is exact: with A = J J^T, d det(A) = 2 det(A) tr(A^-1 J dJ^T), so

        dw/dq_k = w tr(A^-1 J (dJ/dq_k)^T),

    and dJ/dq_k is the task Jacobian's time variation along the unit velocity e_k
    (:meth:`Robot.task_jacobian_dot`): one Jacobian pass and n such passes per gradient.
    q are joint coordinates (angles for continuous joints, see :meth:`Robot.angles`).

    Args:
        robot: The slave whose task Jacobian is used.
    """

    name = "manipulability"

    def __init__(self, robot: Robot):
        self.robot = robot

    def _q(self, angles: np.ndarray) -> np.ndarray:
        robot = self.robot
        return angles if robot.nq == robot.nv else robot.configuration(angles)

    def cost(self, q: np.ndarray) -> float:
        """-sqrt(det(J J^T)), 0 at a singularity."""
        J = self.robot.task_jacobian(self._q(q))
        return -float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))

    def gradient(self, q: np.ndarray) -> np.ndarray:
        """-w tr(A^-1 J dJ_k^T) for each joint k (zero at a singularity, where w = 0)."""
        robot, qc = self.robot, self._q(q)
        J = robot.task_jacobian(qc)
        A = J @ J.T
        w = np.sqrt(max(np.linalg.det(A), 0.0))
        if w == 0.0:
            return np.zeros(robot.nv)
        B = np.linalg.solve(A, J)  # A^-1 J
        unit = np.eye(robot.nv)
        return np.array([-w * np.sum(B * robot.task_jacobian_dot(qc, e)) for e in unit])
