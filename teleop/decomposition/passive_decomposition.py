"""The passive decomposition in operational space, eqs. (19)-(29).

With A = M1b, B = M2b (the master's and the slave's task inertias), NOTES.md 6 gives

    Phi = (A + B)^-1 B,   T = [[I - Phi, Phi], [I, -I]],   S = T diag(J1, J2),
    S_inv = diag(J1^-1, J2g) T^-1,  T^-1 = [[I, Phi], [I, -(I - Phi)]],

with J2g the slave's generalized inverse (J2+ in mode ``paper``, J2bar in mode
``consistent``), so no (n1 + n2)-sized inverse is formed. Then

    Mbar = S_inv^T diag(M1, M2) S_inv = diag(A + B, A Phi)                     (26)
    Cbar = S_inv^T diag(C1, C2) S_inv - Mbar Sdot S_inv                         (27)

and Sdot = [[-Phidot J1 + (I - Phi) J1dot, Phidot J2 + Phi J2dot], [J1dot, -J2dot]] with
Phidot = (A + B)^-1 (Bdot (I - Phi) - Adot Phi), Adot and Bdot from Mdot = C + C^T.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from teleop.decomposition.task_inverse import INVERSES, TaskInverse
from teleop.errors import ConfigError, listing
from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import task_error

MODES = tuple(INVERSES)


@dataclass(frozen=True)
class Decomposition:
    """The decomposed closed loop at one state, eq. (25).

    Attributes:
        Phi: Slave's share of the locked inertia (m, m), eq. (20).
        S: Decomposition matrix (2m, n1 + n2), eq. (19).
        S_inv: Its right inverse (n1 + n2, 2m), eq. (24) or NOTES.md 8.
        S_dot: Time derivative of S (2m, n1 + n2).
        M_L: Locked inertia M1b + M2b (m, m) [kg].
        M_E: Shape inertia (M1b^-1 + M2b^-1)^-1 (m, m) [kg].
        C_L, C_LE, C_EL, C_E: Blocks of Cbar (m, m) [kg/s], eq. (27).
        M_L_dot, M_E_dot: Time derivatives of the two inertias [kg/s].
        xL_dot: Locked (weighted mean) velocity (m,) [m/s], eq. (23).
        xE: Coordination error x1 - x2 (m,) [m], eq. (34).
        xE_dot: Its velocity (m,) [m/s].
        master: The master's task inverse (J1^-1, M1b, ...).
        slave: The slave's task inverse (J2g, M2b, null projector, ...).
    """

    Phi: np.ndarray
    S: np.ndarray
    S_inv: np.ndarray
    S_dot: np.ndarray
    M_L: np.ndarray
    M_E: np.ndarray
    C_L: np.ndarray
    C_LE: np.ndarray
    C_EL: np.ndarray
    C_E: np.ndarray
    M_L_dot: np.ndarray
    M_E_dot: np.ndarray
    xL_dot: np.ndarray
    xE: np.ndarray
    xE_dot: np.ndarray
    master: TaskInverse
    slave: TaskInverse

    @property
    def Mbar(self) -> np.ndarray:
        """The block-diagonal inertia of eq. (26), (2m, 2m) [kg]."""
        m = self.M_L.shape[0]
        out = np.zeros((2 * m, 2 * m))
        out[:m, :m], out[m:, m:] = self.M_L, self.M_E
        return out

    @property
    def Mbar_dot(self) -> np.ndarray:
        """Time derivative of Mbar (2m, 2m) [kg/s]."""
        m = self.M_L.shape[0]
        out = np.zeros((2 * m, 2 * m))
        out[:m, :m], out[m:, m:] = self.M_L_dot, self.M_E_dot
        return out

    @property
    def Cbar(self) -> np.ndarray:
        """The Coriolis matrix of eq. (27), (2m, 2m) [kg/s]."""
        return np.block([[self.C_L, self.C_LE], [self.C_EL, self.C_E]])

    def split_forces(self, tau1: np.ndarray, tau2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Locked and shape components S_inv^T [tau1; tau2] (eqs. 28-29) [N]."""
        n1 = self.master.Jinv.shape[0]
        f = self.S_inv[:n1].T @ tau1 + self.S_inv[n1:].T @ tau2
        m = self.M_L.shape[0]
        return f[:m], f[m:]

    def joint_torques(self, tau_L: np.ndarray, tau_E: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Joint torques [N m] S^T [tau_L; tau_E] that realize the given (29)."""
        n1 = self.master.Jinv.shape[0]
        tau = self.S.T @ np.concatenate([tau_L, tau_E])
        return tau[:n1], tau[n1:]


class PassiveDecomposition:
    """Decomposes a master-slave pair into locked and shape systems.

    Args:
        mode: ``"paper"`` (Euclidean inverses, as printed) or ``"consistent"``
            (inertia-weighted inverses, passive to round-off).
        singular_threshold: Singular value of J [m/rad] below which inverses are damped.
    """

    def __init__(self, mode: str = "consistent", singular_threshold: float = 1e-2):
        if mode not in INVERSES:
            raise ConfigError(f"mode {mode!r} is not known; modes: {listing(MODES)}")
        self.mode = mode
        self.singular_threshold = singular_threshold
        self.inverse = INVERSES[mode](singular_threshold)

    def decompose(self, s1: RobotState, s2: RobotState) -> Decomposition:
        """Decompose at the master state ``s1`` and the slave state ``s2``."""
        inv1 = self.inverse.compute(s1)
        inv2 = self.inverse.compute(s2)
        return self._assemble(s1, s2, inv1, inv2)

    @staticmethod
    def _assemble(s1, s2, inv1: TaskInverse, inv2: TaskInverse) -> Decomposition:
        A, B, Ad, Bd = inv1.Mb, inv2.Mb, inv1.Mb_dot, inv2.Mb_dot
        m, n1 = s1.J.shape
        eye = np.eye(m)
        ML = A + B
        ML_inv = np.linalg.inv(ML)
        Phi = ML_inv @ B
        Psi = eye - Phi
        Phid = ML_inv @ (Bd @ Psi - Ad @ Phi)
        J1, J2, J1d, J2d = s1.J, s2.J, s1.Jdot, s2.Jdot
        n2 = J2.shape[1]
        S, S_dot = np.empty((2 * m, n1 + n2)), np.empty((2 * m, n1 + n2))
        S[:m, :n1], S[:m, n1:], S[m:, :n1], S[m:, n1:] = Psi @ J1, Phi @ J2, J1, -J2
        S_dot[:m, :n1] = Psi @ J1d - Phid @ J1
        S_dot[:m, n1:] = Phid @ J2 + Phi @ J2d
        S_dot[m:, :n1], S_dot[m:, n1:] = J1d, -J2d
        S_inv = np.empty((n1 + n2, 2 * m))
        S_inv[:n1, :m], S_inv[:n1, m:] = inv1.Jinv, inv1.Jinv @ Phi
        S_inv[n1:, :m], S_inv[n1:, m:] = inv2.Jinv, -inv2.Jinv @ Psi
        Si1, Si2 = S_inv[:n1], S_inv[n1:]
        ME = A @ Phi
        ME = 0.5 * (ME + ME.T)
        Cbar = Si1.T @ s1.C @ Si1 + Si2.T @ s2.C @ Si2
        SdSi = S_dot[:, :n1] @ Si1 + S_dot[:, n1:] @ Si2
        Cbar[:m] -= ML @ SdSi[:m]  # Mbar Sdot S_inv, Mbar block-diagonal
        Cbar[m:] -= ME @ SdSi[m:]
        return Decomposition(
            Phi=Phi,
            S=S,
            S_inv=S_inv,
            S_dot=S_dot,
            M_L=ML,
            M_E=ME,
            C_L=Cbar[:m, :m],
            C_LE=Cbar[:m, m:],
            C_EL=Cbar[m:, :m],
            C_E=Cbar[m:, m:],
            M_L_dot=Ad + Bd,
            M_E_dot=Ad @ Phi + A @ Phid,
            xL_dot=Psi @ s1.xdot + Phi @ s2.xdot,
            xE=task_error(s1.x, s1.R, s2.x, s2.R),
            xE_dot=s1.xdot - s2.xdot,
            master=inv1,
            slave=inv2,
        )
