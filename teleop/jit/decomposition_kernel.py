"""The full decomposition at one state, and the products a law in Python needs (entry points).

Every block comes from the products of :mod:`teleop.jit.decomposition_blocks` (the ones the
compiled law uses), applied to unit vectors: column j of S_inv is S_inv e_j, row j of S is
S^T e_j, column k of Sdot is Sdot e_k, and column j of Cbar is Cbar e_j (27).
Results are written into arrays the caller passes.
"""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.decomposition_blocks import (
    cbar_locked,
    cbar_shape,
    locked_velocity,
    null_torque,
    pair_blocks,
    s_dot_locked,
    s_dot_shape,
    s_inv_locked,
    s_inv_shape,
    s_inv_t_locked,
    s_inv_t_shape,
    s_t_apply,
)
from teleop.jit.small_matrix import matmul


@njit
def decompose_into(master, slave, mode, threshold, arm1, arm2, blocks, S, S_inv, S_dot, rates):
    """Fill the decomposition of a master and a slave state.

    Args:
        master: (J1, J1d, M1, C1, x1_dot) of the master, in the slave's task coordinates.
        slave: (J2, J2d, M2, C2, x2_dot) of the slave.
        mode: PAPER or CONSISTENT (:mod:`teleop.jit.task_inverse`).
        threshold: Singular value [m/rad] below which an inverse is damped.
        arm1: Filled with the master's (Jinv, Mb, Mb_dot, N).
        arm2: The same for the slave.
        blocks: Filled with the (m, m) blocks (Phi, M_L, M_E, C_L, C_LE, C_EL, C_E,
            M_L_dot, M_E_dot).
        S: Filled with S (2m, n1 + n2), eq. (19).
        S_inv: Filled with its right inverse (n1 + n2, 2m).
        S_dot: Filled with dS/dt (2m, n1 + n2).
        rates: Filled with (xL_dot, xE_dot) (m,) [m/s], eq. (23).

    Returns:
        (master damped, slave damped): whether each task inverse was damped.
    """
    J1, J1d, M1, C1, xd1 = master
    J2, J2d, M2, C2, xd2 = slave
    inv1, inv2, sp, damped1, damped2 = pair_blocks(
        J1, J1d, M1, C1, J2, J2d, M2, C2, mode, threshold
    )
    _copy_inverse(arm1, inv1)
    _copy_inverse(arm2, inv2)
    Phi, M_L, M_E, C_L, C_LE, C_EL, C_E, M_L_dot, M_E_dot = blocks
    Phi[:, :], M_L[:, :], M_E[:, :] = sp.Phi, sp.ML, sp.ME
    M_L_dot[:, :] = inv1.Mb_dot + inv2.Mb_dot
    M_E_dot[:, :] = matmul(inv1.Mb_dot, sp.Phi) + matmul(inv1.Mb, sp.Phid)
    rates[0][:] = locked_velocity(sp.Phi, sp.Psi, xd1, xd2)
    rates[1][:] = xd1 - xd2
    m, n1 = J1.shape
    zeros, e = np.zeros(m), np.zeros(m)
    arms = (J1, J1d, C1, inv1.Jinv), (J2, J2d, C2, inv2.Jinv)
    for j in range(m):
        e[j] = 1.0
        u1, u2 = s_inv_locked(inv1.Jinv, inv2.Jinv, e)
        _fill_column(arms, sp, u1, u2, j, S_inv, C_L, C_EL)
        S[j, :n1], S[j, n1:] = s_t_apply(J1, J2, sp.Phi, sp.Psi, e, zeros)
        u1, u2 = s_inv_shape(inv1.Jinv, inv2.Jinv, sp.Phi, sp.Psi, e)
        _fill_column(arms, sp, u1, u2, m + j, S_inv, C_LE, C_E)
        S[m + j, :n1], S[m + j, n1:] = s_t_apply(J1, J2, sp.Phi, sp.Psi, zeros, e)
        e[j] = 0.0
    _fill_s_dot(arms, sp, S_dot)
    return damped1, damped2


@njit
def _copy_inverse(arm, inv) -> None:
    """(Jinv, Mb, Mb_dot, N) of one arm into the caller's arrays."""
    arm[0][:, :], arm[1][:, :], arm[2][:, :], arm[3][:, :] = inv.Jinv, inv.Mb, inv.Mb_dot, inv.N


@njit
def _fill_column(arms, sp, u1, u2, c, S_inv, top, bottom) -> None:
    """Column c of S_inv, u = S_inv e_c, and column c mod m of the two Cbar blocks it gives."""
    (J1, J1d, C1, Jinv1), (J2, J2d, C2, Jinv2) = arms
    n1, j = J1.shape[1], c % J1.shape[0]
    S_inv[:n1, c], S_inv[n1:, c] = u1, u2
    top[:, j] = cbar_locked(
        C1, C2, Jinv1, Jinv2, J1, J1d, J2, J2d, sp.Phi, sp.Psi, sp.Phid, sp.ML, u1, u2
    )
    bottom[:, j] = cbar_shape(C1, C2, Jinv1, Jinv2, J1d, J2d, sp.Phi, sp.Psi, sp.ME, u1, u2)


@njit
def _fill_s_dot(arms, sp, S_dot) -> None:
    """Column k of Sdot as Sdot e_k, for every joint k of both arms."""
    (J1, J1d, _, _), (J2, J2d, _, _) = arms
    m, n1 = J1.shape
    u1, u2 = np.zeros(n1), np.zeros(J2.shape[1])
    for k in range(S_dot.shape[1]):
        if k < n1:
            u1[k] = 1.0
        else:
            u2[k - n1] = 1.0
        S_dot[:m, k] = s_dot_locked(J1, J1d, J2, J2d, sp.Phi, sp.Psi, sp.Phid, u1, u2)
        S_dot[m:, k] = s_dot_shape(J1d, J2d, u1, u2)
        u1[:], u2[:] = 0.0, 0.0


@njit
def split_forces_into(Jinv1, Jinv2, Phi, tau1, tau2, f_L, f_E) -> None:
    """Locked and shape components S_inv^T [tau1; tau2] [N] of joint torques, eqs. (28)-(29)."""
    Psi = np.eye(Phi.shape[0]) - Phi
    f_L[:] = s_inv_t_locked(Jinv1, Jinv2, tau1, tau2)
    f_E[:] = s_inv_t_shape(Jinv1, Jinv2, Phi, Psi, tau1, tau2)


@njit
def joint_torques_into(J1, J2, Phi, tau_L, tau_E, tau1, tau2) -> None:
    """Joint torques S^T [tau_L; tau_E] [N m] that realize locked and shape forces."""
    tau1[:], tau2[:] = s_t_apply(J1, J2, Phi, np.eye(Phi.shape[0]) - Phi, tau_L, tau_E)


@njit
def null_torque_into(J, Jinv, N, v, tau_n, damping, out) -> None:
    """The projected null-space torque N (tau_n - D v_N) [N m] into ``out``, eq. (37)."""
    out[:] = null_torque(J, Jinv, N, v, tau_n, damping)
