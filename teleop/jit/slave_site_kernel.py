"""Compiled pieces of the slave site that receives a task force (docs/delay.md, section 7).

With the controller at the master site the slave site receives the slave's task force f2 and
applies tau2 = J2(q2)^T f2 + tau_null(q2, v2) + g2(q2) with its own state. The controller's
slave torque (before gravity, without the null-space term) is the slave rows of S^T,
J2^T (Phi^T tau_L - tau_E): f2 is the one solution of J2^T f2 = tau (J2 of full row rank),

    f2 = (J2 J2^T)^-1 J2 tau,

and the null-space torque (37) needs the slave alone: N (tau_n - D v_N) with the slave's own
generalized inverse, damped near a singularity as the controller damps it (the same helpers as
:mod:`teleop.jit.decomposed_control_kernel`).
"""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.decomposition_blocks import null_torque
from teleop.jit.small_matrix import matmul_nt, matvec, spd_solve
from teleop.jit.task_inverse import gram_damping, task_inverse


@njit
def slave_null_torque(J, Jd, M, C, v, tau_n, damping, mode, threshold, out) -> bool:
    """The slave's projected null-space torque N (tau_n - D v_N) [N m] into ``out``, eq. (37).

    Args:
        J: Slave task Jacobian (m, n2) [m/rad].
        Jd: Its time derivative.
        M: Slave joint inertia (n2, n2) [kg m^2].
        C: Slave Coriolis matrix (n2, n2) [kg m^2/s].
        v: Slave joint velocity (n2,) [rad/s].
        tau_n: Unprojected null-space torque -K_null grad g (n2,) [N m].
        damping: Diagonal of D_null (n2,) or (1,) [N m s/rad].
        mode: PAPER or CONSISTENT (:mod:`teleop.jit.task_inverse`).
        threshold: Singular value [m/rad] below which the inverse is damped.
        out: Filled with the torque (n2,) [N m].

    Returns:
        Whether the slave's inverse was damped near a singularity.
    """
    lam2 = gram_damping(J, threshold)
    inv = task_inverse(J, Jd, M, C, mode, lam2)
    out[:] = null_torque(J, inv.Jinv, inv.N, v, tau_n, damping)
    return lam2 > 0.0


@njit
def transpose_solve(J: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """The force f [N] with J^T f = tau [N m], tau in the range of J^T: (J J^T)^-1 J tau.

    J (m, n), m <= n, of full row rank (for a square J this is J^-T tau). NaNs when J J^T is
    not positive definite (J exactly singular).
    """
    return spd_solve(matmul_nt(J, J), matvec(J, tau))
