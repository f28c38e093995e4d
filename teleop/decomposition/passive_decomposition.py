"""The passive decomposition in operational space, eqs. (19)-(29).

With A = M1b, B = M2b (the master's and the slave's task inertias) and J2g the slave's
generalized inverse (J2+ in mode ``paper``, J2bar in mode ``consistent``):

    Phi = (A + B)^-1 B,   T = [[I - Phi, Phi], [I, -I]],   S = T diag(J1, J2),
    S_inv = diag(J1^-1, J2g) T^-1,  T^-1 = [[I, Phi], [I, -(I - Phi)]],
    Mbar = S_inv^T diag(M1, M2) S_inv = diag(A + B, A Phi)                     (26)
    Cbar = S_inv^T diag(C1, C2) S_inv - Mbar Sdot S_inv                         (27)

so no (n1 + n2)-sized inverse is formed (``docs/decomposition.md``: the structure of S, why
the printed variant is not skew-symmetric for n2 > n1, Sdot from Jdot and Mdot = C + C^T).
Every block is computed by the compiled kernel :func:`teleop.jit.decomposition_kernel.
decompose_into`, from the same products the compiled control law uses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from teleop.decomposition.task_inverse import MODE_CODES, TaskInverse
from teleop.errors import ConfigError, listing
from teleop.jit.decomposition_kernel import decompose_into, joint_torques_into, split_forces_into
from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import task_error

MODES = tuple(MODE_CODES)


@dataclass(frozen=True)
class Decomposition:
    """The decomposed closed loop at one state, eq. (25).

    Attributes:
        Phi: Slave's share of the locked inertia (m, m), eq. (20).
        S: Decomposition matrix (2m, n1 + n2), eq. (19).
        S_inv: Its right inverse (n1 + n2, 2m), eq. (24) (inertia-weighted in ``consistent``).
        S_dot: Time derivative of S (2m, n1 + n2).
        M_L: Locked inertia M1b + M2b (m, m) [kg].
        M_E: Shape inertia (M1b^-1 + M2b^-1)^-1 (m, m) [kg].
        C_L, C_LE, C_EL, C_E: Blocks of Cbar (m, m) [kg/s], eq. (27).
        M_L_dot, M_E_dot: Time derivatives of the two inertias [kg/s].
        xL_dot: Locked (weighted mean) velocity (m,) [m/s], eq. (23).
        xE: Coordination error x1 - x2 (m,) [m], eq. (34).
        xE_dot: Its velocity (m,) [m/s].
        master: The master's task inverse (J1, J1^-1, M1b, ...).
        slave: The slave's task inverse (J2, J2g, M2b, null projector, ...).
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
    def damped(self) -> bool:
        """Whether some task inverse was damped near a singularity."""
        return self.master.damped or self.slave.damped

    @property
    def Mbar(self) -> np.ndarray:
        """The block-diagonal inertia of eq. (26), (2m, 2m) [kg]."""
        return _block_diagonal(self.M_L, self.M_E)

    @property
    def Mbar_dot(self) -> np.ndarray:
        """Time derivative of Mbar (2m, 2m) [kg/s]."""
        return _block_diagonal(self.M_L_dot, self.M_E_dot)

    @property
    def Cbar(self) -> np.ndarray:
        """The Coriolis matrix of eq. (27), (2m, 2m) [kg/s]."""
        return np.block([[self.C_L, self.C_LE], [self.C_EL, self.C_E]])

    def split_forces(self, tau1: np.ndarray, tau2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Locked and shape components S_inv^T [tau1; tau2] (eqs. 28-29) [N]."""
        f_L, f_E = np.empty(len(self.xE)), np.empty(len(self.xE))
        split_forces_into(self.master.Jinv, self.slave.Jinv, self.Phi, tau1, tau2, f_L, f_E)
        return f_L, f_E

    def joint_torques(self, tau_L: np.ndarray, tau_E: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Joint torques [N m] S^T [tau_L; tau_E] that realize the given (29)."""
        tau1, tau2 = np.empty(self.master.J.shape[1]), np.empty(self.slave.J.shape[1])
        joint_torques_into(self.master.J, self.slave.J, self.Phi, tau_L, tau_E, tau1, tau2)
        return tau1, tau2


class PassiveDecomposition:
    """Decomposes a master-slave pair into locked and shape systems.

    Args:
        mode: ``"paper"`` (Euclidean inverses, as printed) or ``"consistent"``
            (inertia-weighted inverses, passive to round-off).
        singular_threshold: Singular value of J [m/rad] below which inverses are damped.
    """

    def __init__(self, mode: str = "consistent", singular_threshold: float = 1e-2):
        if mode not in MODE_CODES:
            raise ConfigError(f"mode {mode!r} is not known; modes: {listing(MODES)}")
        self.mode = mode
        self.mode_code = MODE_CODES[mode]
        self.singular_threshold = float(singular_threshold)

    def decompose(self, s1: RobotState, s2: RobotState) -> Decomposition:
        """Decompose at the master state ``s1`` (mapped) and the slave state ``s2``."""
        (m, n1), n2 = s1.J.shape, s2.J.shape[1]
        arm1, arm2 = _arm_arrays(n1, m), _arm_arrays(n2, m)
        blocks = tuple(np.empty((m, m)) for _ in range(9))
        S, S_dot = np.empty((2 * m, n1 + n2)), np.empty((2 * m, n1 + n2))
        S_inv = np.empty((n1 + n2, 2 * m))
        rates = (np.empty(m), np.empty(m))
        damped1, damped2 = decompose_into(
            (s1.J, s1.Jdot, s1.M, s1.C, s1.xdot), (s2.J, s2.Jdot, s2.M, s2.C, s2.xdot),
            self.mode_code, self.singular_threshold, arm1, arm2, blocks, S, S_inv, S_dot, rates,
        )  # fmt: skip
        Phi, M_L, M_E, C_L, C_LE, C_EL, C_E, M_L_dot, M_E_dot = blocks
        return Decomposition(
            Phi=Phi, S=S, S_inv=S_inv, S_dot=S_dot, M_L=M_L, M_E=M_E,
            C_L=C_L, C_LE=C_LE, C_EL=C_EL, C_E=C_E, M_L_dot=M_L_dot, M_E_dot=M_E_dot,
            xL_dot=rates[0], xE=task_error(s1.x, s1.R, s2.x, s2.R), xE_dot=rates[1],
            master=TaskInverse(s1.J, *arm1, damped=bool(damped1)),
            slave=TaskInverse(s2.J, *arm2, damped=bool(damped2)),
        )  # fmt: skip


def _arm_arrays(n: int, m: int) -> tuple[np.ndarray, ...]:
    """Empty (Jinv, Mb, Mb_dot, N) of an arm with n joints in an m-dimensional task."""
    return np.empty((n, m)), np.empty((m, m)), np.empty((m, m)), np.empty((n, n))


def _block_diagonal(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """diag(a, b) for two (m, m) blocks."""
    m = a.shape[0]
    out = np.zeros((2 * m, 2 * m))
    out[:m, :m], out[m:, m:] = a, b
    return out
