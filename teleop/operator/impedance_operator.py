"""A scripted operator: a human hand as an impedance pulling the master along a path."""

from __future__ import annotations

import numpy as np

from teleop.operator.reference_path import ReferencePath


class ImpedanceOperator:
    """The hand's task-space force f_h = K_h (x_ref - x1) + D_h (xref_dot - x1_dot) [N].

    The joint torque it exerts on the master is tau_h = J1^T f_h, so every run has a
    known true human torque.

    Args:
        path: The reference path of the hand [m].
        stiffness: Diagonal of K_h (m,) or scalar [N/m].
        damping: Diagonal of D_h (m,) or scalar [N s/m].
    """

    def __init__(self, path: ReferencePath, stiffness, damping):
        self.path = path
        self.stiffness = np.asarray(stiffness, dtype=float)
        self.damping = np.asarray(damping, dtype=float)

    def force(self, t: float, x: np.ndarray, xdot: np.ndarray) -> np.ndarray:
        """Task-space hand force [N] at time t [s], master at x [m], xdot [m/s]."""
        x_ref, v_ref = self.path(t)
        return self.stiffness * (x_ref - x) + self.damping * (v_ref - xdot)

    def joint_torque(self, t: float, x: np.ndarray, xdot: np.ndarray, J: np.ndarray) -> np.ndarray:
        """Human joint torque J1^T f_h [N m]."""
        return J.T @ self.force(t, x, xdot)
