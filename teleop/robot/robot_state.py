"""Everything a control step needs of one arm at one state, from one kinematics update."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from teleop.jit.dynamics_kernel import joint_acceleration, kinetic_energy


@dataclass(slots=True)
class RobotState:
    """Joint-space dynamics and task-space kinematics of one arm at (q, v).

    The dynamics are those of eq. (1): ``M(q) qdd + C(q, v) v + g(q) = tau + tau_f``.
    A plain slotted dataclass (cheap to build at 1 kHz): treat it as read-only.

    Attributes:
        q: Joint configuration (nq,) [rad or m].
        v: Joint velocity (nv,) [rad/s].
        M: Joint-space inertia (nv, nv) [kg m^2], full symmetric (CRBA).
        C: Coriolis matrix (nv, nv) [kg m^2/s], Christoffel-consistent: Mdot = C + C^T.
        g: Generalized gravity (nv,) [N m].
        x: Task position (m,) [m], eq. (5).
        xdot: Task velocity J v (m,) [m/s], eq. (6).
        J: Task Jacobian (m, nv) [m/rad].
        Jdot: Time derivative of J along v (m, nv) [m/(rad s)].
        R: Frame orientation (3, 3) for a pose task, else None.
        potential_energy: Gravitational potential energy [J] (0 without gravity).
    """

    q: np.ndarray
    v: np.ndarray
    M: np.ndarray
    C: np.ndarray
    g: np.ndarray
    x: np.ndarray
    xdot: np.ndarray
    J: np.ndarray
    Jdot: np.ndarray
    R: np.ndarray | None = None
    potential_energy: float = 0.0

    @property
    def task_coordinates(self) -> np.ndarray:
        """X [m], and for a pose the rotation vector log(R) [rad] after it (m,)."""
        return self.x if self.R is None else np.concatenate([self.x, pin.log3(self.R)])

    @property
    def Mdot(self) -> np.ndarray:
        """Time derivative of M along v [kg m^2/s]: Mdot = C + C^T (docs/decomposition.md)."""
        return self.C + self.C.T

    def acceleration(self, tau: np.ndarray) -> np.ndarray:
        """Joint acceleration [rad/s^2] under the joint torque tau: M^-1 (tau - C v - g), (1)."""
        return joint_acceleration(self.M, self.C, self.g, self.v, tau)

    @property
    def kinetic_energy(self) -> float:
        """Kinetic energy 1/2 v^T M v [J], eq. (16)."""
        return kinetic_energy(self.M, self.v)
