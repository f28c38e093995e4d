"""A scripted operator: a human hand as an impedance pulling the master along a path."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from teleop.operator.reference_path import ReferencePath


class ImpedanceOperator:
    """The hand's task-space force f_h = K_h (x_ref - x1) + D_h (xref_dot - x1_dot) [N].

    The joint torque it exerts on the master is tau_h = J1^T f_h, so every run has a
    known true human torque. For a pose task the hand also holds the orientation it found
    at the start, with a torque k_r log(R_ref R1^T) - d_r w1 [N m].

    Args:
        path: The reference path of the hand [m] (positions only).
        stiffness: Diagonal of K_h (m,) or scalar [N/m].
        damping: Diagonal of D_h (m,) or scalar [N s/m].
        rotational_stiffness: k_r [N m/rad] (pose tasks).
        rotational_damping: d_r [N m s/rad] (pose tasks).
        clutch: (press, release) time intervals [s] during which the clutch is pressed.
    """

    def __init__(
        self,
        path: ReferencePath,
        stiffness,
        damping,
        rotational_stiffness: float = 0.0,
        rotational_damping: float = 0.0,
        clutch: Sequence[Sequence[float]] = (),
    ):
        self.path = path
        self.stiffness = np.asarray(stiffness, dtype=float)
        self.damping = np.asarray(damping, dtype=float)
        self.rotational_stiffness = float(rotational_stiffness)
        self.rotational_damping = float(rotational_damping)
        self.clutch = [(float(a), float(b)) for a, b in clutch]
        self.R_ref: np.ndarray | None = None

    def start(self, R1: np.ndarray | None) -> None:
        """Remember the master's initial orientation (pose tasks)."""
        self.R_ref = None if R1 is None else R1.copy()

    def clutch_pressed(self, t: float) -> bool:
        """Whether the operator holds the clutch at time t [s]."""
        return any(a <= t < b for a, b in self.clutch)

    def force(self, t: float, x: np.ndarray, xdot: np.ndarray) -> np.ndarray:
        """Hand force on the position coordinates [N] at time t [s], master at x, xdot."""
        x_ref, v_ref = self.path(t)
        return self.stiffness * (x_ref - x) + self.damping * (v_ref - xdot[: len(x)])

    def joint_torque(self, t: float, x, xdot, J, R=None) -> np.ndarray:
        """Human joint torque J1^T [f_h; m_h] [N m]."""
        k = len(x)
        tau = J[:k].T @ self.force(t, x, xdot)
        if R is not None and self.R_ref is not None and self.rotational_stiffness > 0:
            moment = self.rotational_stiffness * pin.log3(self.R_ref @ R.T)
            moment -= self.rotational_damping * xdot[3:]
            tau += J[3:].T @ moment
        return tau
