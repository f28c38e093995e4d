"""One compiled control step of the decomposed loop: eqs. (19)-(38) from both arms' dynamics.

The same algebra as :class:`~teleop.decomposition.PassiveDecomposition` followed by the
shape (32), locked (35) and null-space (37) controllers, but only what the torques need,
from matrix-vector products through the block structure of NOTES.md 6:

    S_inv = [[J1^-1, J1^-1 Phi], [J2g, -J2g Psi]],  Psi = I - Phi,
    Cbar w = S_inv^T diag(C1, C2) S_inv w - diag(M_L, M_E) Sdot S_inv w       (27)

so that, with u = S_inv w,

    C_LE xE_dot = J1^-T C1 u1 + J2g^T C2 u2 - M_L ((Psi J1d - Phid J1) u1 + (Phid J2 + Phi J2d) u2)
                  for u1 = J1^-1 Phi xE_dot, u2 = -J2g Psi xE_dot;
    C_EL xL_dot = Phi^T J1^-T C1 u1 - Psi^T J2g^T C2 u2 - M_E (J1d u1 - J2d u2)
                  for u1 = J1^-1 xL_dot, u2 = J2g xL_dot.
"""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matmul, matvec, matvec_t, spd_inverse, symmetrize
from teleop.jit.task_inverse import INCONCLUSIVE, gram_damping, task_inverse


@njit
def _locked_coupling(xE_dot, Jinv1, Jinv2, C1, C2, J1, J1d, J2, J2d, Phi, Psi, Phid, ML):
    """C_LE xE_dot [N], the locked controller's torque (35)."""
    u1 = matvec(Jinv1, matvec(Phi, xE_dot))
    u2 = -matvec(Jinv2, matvec(Psi, xE_dot))
    out = matvec_t(Jinv1, matvec(C1, u1)) + matvec_t(Jinv2, matvec(C2, u2))
    sd = matvec(Psi, matvec(J1d, u1)) - matvec(Phid, matvec(J1, u1))
    sd += matvec(Phid, matvec(J2, u2)) + matvec(Phi, matvec(J2d, u2))
    return out - matvec(ML, sd)


@njit
def _shape_coupling(xL_dot, Jinv1, Jinv2, C1, C2, J1d, J2d, Phi, Psi, ME):
    """C_EL xL_dot [N], the coupling the shape controller (32) cancels."""
    u1, u2 = matvec(Jinv1, xL_dot), matvec(Jinv2, xL_dot)
    out = matvec_t(Phi, matvec_t(Jinv1, matvec(C1, u1)))
    out -= matvec_t(Psi, matvec_t(Jinv2, matvec(C2, u2)))
    return out - matvec(ME, matvec(J1d, u1) - matvec(J2d, u2))


@njit
def decomposed_control(
    J1, J1d, M1, C1, xd1,
    J2, J2d, M2, C2, xd2, v2,
    xE, tau_h, tau_e, kp, kv, tau_n, null_damping, mode, threshold, lam1, lam2, out,
) -> int:  # fmt: skip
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
        null_damping: Diagonal of D_null (n2,) [N m s/rad].
        mode: PAPER or CONSISTENT.
        threshold: Singular value [m/rad] below which an inverse is damped.
        lam1: Master damping lambda^2, or negative to decide it here (:func:`gram_damping`).
        lam2: The same for the slave.
        out: Filled with [tau1 (n1), tau2 (n2), tau_L (m), tau_E (m), tau_null (n2)]:
            tau1 = J1^T (Psi^T tau_L + tau_E) and tau2 = J2^T (Phi^T tau_L - tau_E), which is
            S^T [tau_L; tau_E]; tau_L (35); tau_E (32); tau_null = N (tau_n - D v_N) (37).

    Returns:
        1 if an inverse was damped, 0 if not; -1 (master), -2 (slave) or -3 (both) when the
        cheap singularity test was inconclusive and ``out`` was left alone: call again with
        that arm's lambda^2 from its smallest eigenvalue.
    """
    m, n1 = J1.shape
    n2 = J2.shape[1]
    lam1 = gram_damping(J1, threshold) if lam1 < 0.0 else lam1
    lam2 = gram_damping(J2, threshold) if lam2 < 0.0 else lam2
    status = -int(lam1 == INCONCLUSIVE) - 2 * int(lam2 == INCONCLUSIVE)
    if status < 0:
        return status
    Jinv1, A, Ad, _ = task_inverse(J1, J1d, M1, C1, mode, lam1)
    Jinv2, B, Bd, N2 = task_inverse(J2, J2d, M2, C2, mode, lam2)
    ML_inv = spd_inverse(A + B)
    Phi = matmul(ML_inv, B)
    Psi = np.eye(m) - Phi
    Phid = matmul(ML_inv, matmul(Bd, Psi) - matmul(Ad, Phi))
    ME = symmetrize(matmul(A, Phi))
    xL_dot = matvec(Psi, xd1) + matvec(Phi, xd2)
    xE_dot = xd1 - xd2
    tau_L = _locked_coupling(xE_dot, Jinv1, Jinv2, C1, C2, J1, J1d, J2, J2d, Phi, Psi, Phid, A + B)
    C_EL_xL = _shape_coupling(xL_dot, Jinv1, Jinv2, C1, C2, J1d, J2d, Phi, Psi, ME)
    tau_fE = matvec_t(Phi, matvec_t(Jinv1, tau_h)) - matvec_t(Psi, matvec_t(Jinv2, tau_e))
    tau_E = C_EL_xL - kv * xE_dot - kp * xE - tau_fE  # (32), with (28)-(29) for tau_fE
    v_null = v2 - matvec(Jinv2, matvec(J2, v2))
    out[:n1] = matvec_t(J1, matvec_t(Psi, tau_L) + tau_E)
    out[n1 : n1 + n2] = matvec_t(J2, matvec_t(Phi, tau_L) - tau_E)
    out[n1 + n2 : n1 + n2 + m] = tau_L
    out[n1 + n2 + m : n1 + n2 + 2 * m] = tau_E
    out[n1 + n2 + 2 * m :] = matvec(N2, tau_n - null_damping * v_null)
    return int(lam1 > 0.0 or lam2 > 0.0)
