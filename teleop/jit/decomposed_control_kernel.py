"""The standard law of one control tick, compiled: shape (32), locked (35), null space (37).

Forms only what the torques need, from matrix-vector products through the block structure
of S (:mod:`teleop.jit.decomposition_blocks`, shared with the full decomposition):

    tau_L = C_LE xE_dot                              = locked rows of Cbar [0; xE_dot]   (35)
    tau_E = C_EL xL_dot - Kv xE_dot - Kp xE - tau_fE,  C_EL xL_dot = shape rows of
            Cbar [xL_dot; 0],  tau_fE = shape rows of S_inv^T [tau_h; tau_e]          (32)
    [tau1; tau2] = S^T [tau_L; tau_E],   tau_null = N (tau_n - D v_N)                 (37)

On request (a ``terms`` buffer with rows) the kernel also gives each term's joint torque, S^T
of its task force (shape spring, shape damping, force cancellation, coupling) or the
null-space torque's two parts, for the energy books (``docs/energy.md``); the torques in
``out`` are computed the same way with or without it.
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
    s_inv_locked,
    s_inv_shape,
    s_inv_t_shape,
    s_t_apply,
)


@njit
def decomposed_control(
    J1, J1d, M1, C1, xd1,
    J2, J2d, M2, C2, xd2, v2,
    xE, tau_h, tau_e, kp, kv, tau_n, null_damping, mode, threshold, out, terms,
) -> bool:  # fmt: skip
    """Torques of one control tick (before gravity compensation and saturation).

    Args:
        J1: Master task Jacobian (m, n1), mapped coordinates.
        J1d: Its time derivative.
        M1: Master joint inertia (n1, n1) [kg m^2].
        C1: Master Coriolis matrix (n1, n1).
        xd1: Master task velocity (m,), mapped [m/s].
        J2: Slave task Jacobian (m, n2).
        J2d: Its time derivative.
        M2: Slave joint inertia (n2, n2) [kg m^2].
        C2: Slave Coriolis matrix (n2, n2).
        xd2: Slave task velocity (m,) [m/s].
        v2: Slave joint velocity (n2,) [rad/s].
        xE: Coordination error (m,) [m].
        tau_h: Human joint torque the controller uses (n1,) [N m].
        tau_e: Environment joint torque on the slave (n2,) [N m].
        kp: Shape stiffness diagonal (m,) [N/m].
        kv: Shape damping diagonal (m,) [N s/m].
        tau_n: Null-space torque before projection, -K_null grad g (n2,) [N m].
        null_damping: Diagonal of D_null (n2,) or (1,) [N m s/rad].
        mode: PAPER or CONSISTENT (:mod:`teleop.jit.task_inverse`).
        threshold: Singular value [m/rad] below which an inverse is damped.
        out: Filled with [tau1 (n1), tau2 (n2), tau_L (m), tau_E (m), tau_null (n2)].
        terms: (0, n1 + n2) for none, or (6, n1 + n2): filled with the joint torques [N m]
            of (:data:`teleop.control.energy_terms.LAW_TERMS`) shape spring S^T [0; -Kp xE],
            shape damping S^T [0; -Kv xE_dot], force cancellation S^T [0; -tau_fE], coupling
            S^T [tau_L; C_EL xL_dot], null gradient [0; N tau_n], null damping [0; -N D v_N].

    Returns:
        Whether some task inverse was damped near a singularity.
    """
    m, n1 = J1.shape
    n2 = J2.shape[1]
    inv1, inv2, split, damped1, damped2 = pair_blocks(
        J1, J1d, M1, C1, J2, J2d, M2, C2, mode, threshold
    )
    Jinv1, Jinv2, (Phi, Psi, Phid, ML, ME) = inv1.Jinv, inv2.Jinv, split
    xL_dot = locked_velocity(Phi, Psi, xd1, xd2)
    xE_dot = xd1 - xd2
    u1, u2 = s_inv_shape(Jinv1, Jinv2, Phi, Psi, xE_dot)
    tau_L = cbar_locked(C1, C2, Jinv1, Jinv2, J1, J1d, J2, J2d, Phi, Psi, Phid, ML, u1, u2)
    u1, u2 = s_inv_locked(Jinv1, Jinv2, xL_dot)
    tau_fE = s_inv_t_shape(Jinv1, Jinv2, Phi, Psi, tau_h, tau_e)
    c_EL = cbar_shape(C1, C2, Jinv1, Jinv2, J1d, J2d, Phi, Psi, ME, u1, u2)
    tau_E = c_EL - kv * xE_dot - kp * xE - tau_fE
    tau1, tau2 = s_t_apply(J1, J2, Phi, Psi, tau_L, tau_E)
    out[:n1] = tau1
    out[n1 : n1 + n2] = tau2
    out[n1 + n2 : n1 + n2 + m] = tau_L
    out[n1 + n2 + m : n1 + n2 + 2 * m] = tau_E
    out[n1 + n2 + 2 * m :] = null_torque(J2, inv2.Jinv, inv2.N, v2, tau_n, null_damping)
    if terms.shape[0] > 0:
        zero = np.zeros(m)
        forces = ((zero, -kp * xE), (zero, -kv * xE_dot), (zero, -tau_fE), (tau_L, c_EL))
        for row in range(4):
            t1, t2 = s_t_apply(J1, J2, Phi, Psi, forces[row][0], forces[row][1])
            terms[row, :n1] = t1
            terms[row, n1:] = t2
        terms[4:, :n1] = 0.0
        terms[4, n1:] = null_torque(J2, inv2.Jinv, inv2.N, v2, tau_n, np.zeros(1))
        terms[5, n1:] = out[n1 + n2 + 2 * m :] - terms[4, n1:]
    return damped1 or damped2
