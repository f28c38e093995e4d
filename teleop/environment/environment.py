"""Base class of the slave's environment: a task-space force on its end-effector."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np


class Environment(ABC):
    """Something the slave's end-effector touches; subclasses supply the force.

    The joint torque follows as tau_f2 = J2^T f, eq. (52).
    """

    @abstractmethod
    def force(self, x: np.ndarray, xdot: np.ndarray) -> np.ndarray:
        """Task-space force f (m,) [N] on the end-effector at x [m], xdot [m/s]."""

    def load(self, x: np.ndarray, xdot: np.ndarray, J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Joint torque J^T f [N m], eq. (52), and the force f [N] itself.

        Args:
            x: Position [m] of the end-effector (m,).
            xdot: Its velocity [m/s] (m,).
            J: The Jacobian rows of those coordinates (m, nv).
        """
        f = self.force(x, xdot)
        return J.T @ f, f

    def joint_torque(self, x: np.ndarray, xdot: np.ndarray, J: np.ndarray) -> np.ndarray:
        """Joint torque J^T f [N m], eq. (52) (see :meth:`load`)."""
        return self.load(x, xdot, J)[0]


class CompositeEnvironment(Environment):
    """Several environments acting at once: their forces add."""

    def __init__(self, parts: list[Environment]):
        self.parts = list(parts)

    def force(self, x: np.ndarray, xdot: np.ndarray) -> np.ndarray:
        """Sum of the parts' forces [N]."""
        if not self.parts:
            return np.zeros_like(x)
        first, *rest = self.parts
        total = first.force(x, xdot)
        for part in rest:
            total = total + part.force(x, xdot)
        return total
