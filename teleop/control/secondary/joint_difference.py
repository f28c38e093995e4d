"""The paper's secondary task: two joints at the same angle, g = (q_i - q_j)^2."""

from __future__ import annotations

import numpy as np

from teleop.control.secondary.secondary_task import SecondaryTask


class JointDifferenceTask(SecondaryTask):
    """g(q) = (q_i - q_j)^2 [rad^2]; Section 5 uses joints 2 and 3 (indices 1, 2).

    Args:
        i: Index of the first joint (0-based, in q).
        j: Index of the second joint.
    """

    name = "joint_difference"

    def __init__(self, i: int = 1, j: int = 2):
        self.i, self.j = i, j

    def cost(self, q: np.ndarray) -> float:
        """(q_i - q_j)^2."""
        return float((q[self.i] - q[self.j]) ** 2)

    def gradient(self, q: np.ndarray) -> np.ndarray:
        """2 (q_i - q_j) (e_i - e_j)."""
        grad = np.zeros(q.shape[0])
        d = 2.0 * (q[self.i] - q[self.j])
        grad[self.i], grad[self.j] = d, -d
        return grad
