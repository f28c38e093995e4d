"""The paper's secondary task: two joints at the same angle, g = (q_i - q_j)^2."""

from __future__ import annotations

import numpy as np

from teleop.control.secondary.secondary_task import SecondaryTask
from teleop.jit.angle_kernel import joint_errors


class JointDifferenceTask(SecondaryTask):
    """g(q) = d^2 [rad^2], d = q_i - q_j; Section 5 uses joints 2 and 3 (indices 1, 2).

    If either joint is continuous, d is taken the short way round (within [-pi, pi)).

    Args:
        i: Index of the first joint (0-based, in the joint coordinates).
        j: Index of the second joint.
        continuous: Which coordinates are continuous joints' angles (nv,) (default: none).
    """

    name = "joint_difference"

    def __init__(self, i: int = 1, j: int = 2, continuous: np.ndarray | None = None):
        self.i, self.j = i, j
        self._wraps = continuous is not None and bool(continuous[i] or continuous[j])

    def _difference(self, q: np.ndarray) -> float:
        if not self._wraps:
            return float(q[self.i] - q[self.j])
        pair = np.array([float(q[self.i])])
        return float(joint_errors(pair, np.array([float(q[self.j])]), np.ones(1, bool))[0])

    def cost(self, q: np.ndarray) -> float:
        """d^2."""
        return self._difference(q) ** 2

    def gradient(self, q: np.ndarray) -> np.ndarray:
        """2 d (e_i - e_j)."""
        grad = np.zeros(q.shape[0])
        d = 2.0 * self._difference(q)
        grad[self.i], grad[self.j] = d, -d
        return grad
