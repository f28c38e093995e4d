"""Generalized inverses of a task Jacobian, and the task-space inertia each induces.

The two variants of the decomposition differ only here:

* :class:`EuclideanInverse`, the paper's: ``J+ = J^T (J J^T)^-1`` (eq. 9), task inertia
  ``Mb = J+^T M J+`` (eqs. 21-22), null-space projector ``I - J+ J`` (eq. 37).
* :class:`InertiaWeightedInverse` (NOTES.md 8): ``Jbar = M^-1 J^T Lambda``,
  ``Lambda = (J M^-1 J^T)^-1 = Mb``, projector ``I - J^T Jbar^T``.

For a square Jacobian both are ``J^-1`` and ``Mb = J^-T M J^-1``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from teleop.robot.robot_state import RobotState


@dataclass(frozen=True)
class TaskInverse:
    """A right inverse of J at one state and what the decomposition needs of it.

    Attributes:
        Jinv: Right inverse (n, m), J Jinv = I.
        Mb: Task-space inertia Jinv^T M Jinv (m, m) [kg].
        Mb_dot: Its time derivative along the state's velocity [kg/s].
        N: Null-space projector (n, n) applied to joint torques, eq. (37).
        damped: Whether the inverse was damped (J close to singular).
    """

    Jinv: np.ndarray
    Mb: np.ndarray
    Mb_dot: np.ndarray
    N: np.ndarray
    damped: bool = False

    def null_velocity(self, J: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Joint velocity of the self-motion, (I - Jinv J) v [rad/s]."""
        return v - self.Jinv @ (J @ v)


class JacobianInverse(ABC):
    """Computes a :class:`TaskInverse` from a robot state; subclasses pick the inverse.

    Near a singularity the inverse is damped (Nakamura-Hanafusa): when the smallest
    singular value sigma of J falls below ``threshold`` [m/rad], lambda^2 =
    (1 - (sigma / threshold)^2) threshold^2 is added to the Gram matrix before inverting.
    The right inverse is then only approximate (J Jinv != I) while it lasts.

    Args:
        threshold: Singular value [m/rad] below which damping starts (0: never).
    """

    name: str

    def __init__(self, threshold: float = 1e-2):
        self.threshold = threshold

    def damping(self, G: np.ndarray) -> float:
        """lambda^2 for the Gram matrix G = J J^T: 0 away from singularities.

        The smallest eigenvalue of G is at least det(G) / trace(G)^(m-1); only when that cheap
        bound falls below threshold^2 is the eigenvalue computed.
        """
        if self.threshold <= 0:
            return 0.0
        t2 = self.threshold**2
        m = G.shape[0]
        trace = float(np.trace(G))
        if m == 1:
            sigma2 = trace
        elif float(np.linalg.det(G)) >= t2 * trace ** (m - 1):
            return 0.0
        else:
            sigma2 = max(float(np.linalg.eigvalsh(G)[0]), 0.0)
        return 0.0 if sigma2 >= t2 else (1.0 - sigma2 / t2) * t2

    @abstractmethod
    def compute(self, state: RobotState) -> TaskInverse:
        """The inverse, task inertia, its derivative and the projector at ``state``."""


class EuclideanInverse(JacobianInverse):
    """The paper's Moore-Penrose inverse, eq. (9).

    With G = J J^T:  dJ+/dt = (I - J+ J) Jdot^T G^-1 - J+ Jdot J+, and
    dMb/dt = P + P^T + J+^T Mdot J+ with P = (dJ+/dt)^T M J+.
    """

    name = "paper"

    def compute(self, state: RobotState) -> TaskInverse:
        """See the class docstring."""
        J, Jd, M = state.J, state.Jdot, state.M
        n = J.shape[1]
        G = J @ J.T
        lam2 = self.damping(G)
        if lam2 > 0:
            G = G + lam2 * np.eye(J.shape[0])
        G_inv = np.linalg.inv(G)
        Jinv = J.T @ G_inv
        N = np.eye(n) - Jinv @ J
        Jinv_dot = N @ Jd.T @ G_inv - Jinv @ Jd @ Jinv
        MJ = M @ Jinv
        Mb = Jinv.T @ MJ
        P = Jinv_dot.T @ MJ
        Mb_dot = P + P.T + Jinv.T @ state.Mdot @ Jinv
        return TaskInverse(Jinv=Jinv, Mb=0.5 * (Mb + Mb.T), Mb_dot=Mb_dot, N=N, damped=lam2 > 0)


class InertiaWeightedInverse(JacobianInverse):
    """The dynamically consistent inverse of NOTES.md 8.

    Lambda = (J M^-1 J^T)^-1,  Jbar = M^-1 J^T Lambda, and
    dLambda/dt = -Lambda Jdot Jbar - (Lambda Jdot Jbar)^T + Jbar^T Mdot Jbar.
    """

    name = "consistent"

    def compute(self, state: RobotState) -> TaskInverse:
        """See the class docstring."""
        J, M = state.J, state.M
        n = J.shape[1]
        M_inv = np.linalg.inv(M)
        Y = M_inv @ J.T
        lam2 = self.damping(J @ J.T)
        G = J @ Y
        if lam2 > 0:  # damping scaled by the mean inverse inertia, to keep units
            G = G + lam2 * np.trace(M_inv) / n * np.eye(J.shape[0])
        Lam = np.linalg.inv(G)
        Lam = 0.5 * (Lam + Lam.T)
        Jbar = Y @ Lam
        P = Lam @ state.Jdot @ Jbar
        Mb_dot = -P - P.T + Jbar.T @ state.Mdot @ Jbar
        N = np.eye(n) - J.T @ Jbar.T
        return TaskInverse(Jinv=Jbar, Mb=Lam, Mb_dot=Mb_dot, N=N, damped=lam2 > 0)


INVERSES: dict[str, type[JacobianInverse]] = {
    EuclideanInverse.name: EuclideanInverse,
    InertiaWeightedInverse.name: InertiaWeightedInverse,
}
