"""The decomposition's algebra as products through the block structure of S (helpers).

Written once here and shared by the fused control law
(:mod:`teleop.jit.decomposed_control_kernel`) and the full decomposition
(:mod:`teleop.jit.decomposition_kernel`, which applies the same products to unit vectors to
form the matrices). With A = M1b, B = M2b and J2g the slave's generalized inverse
(``docs/decomposition.md``):

    Phi = (A + B)^-1 B,  Psi = I - Phi,  M_L = A + B,  M_E = A Phi           (20), (26)
    S = [[Psi J1, Phi J2], [J1, -J2]],  S_inv = [[J1^-1, J1^-1 Phi], [J2g, -J2g Psi]]  (19), (24)
    Sdot = [[Psi J1d - Phid J1, Phid J2 + Phi J2d], [J1d, -J2d]],
    Phid = (A + B)^-1 (Bdot Psi - Adot Phi)
    Cbar w = S_inv^T diag(C1, C2) u - diag(M_L, M_E) Sdot u,  u = S_inv w       (27)

so no (n1 + n2)-sized matrix is formed. Helpers only, not called from Python (:mod:`teleop.jit`),
inlined into the kernels that call them (:func:`~teleop.jit.compile.njit_inline`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.jit.compile import njit_inline
from teleop.jit.small_matrix import matmul, matvec, matvec_t, spd_inverse, symmetrize
from teleop.jit.task_inverse import gram_damping, task_inverse


class Split(NamedTuple):
    """The (m, m) blocks of the locked/shape split: Phi (20), Psi = I - Phi, dPhi/dt, M_L, M_E."""

    Phi: np.ndarray
    Psi: np.ndarray
    Phid: np.ndarray
    ML: np.ndarray
    ME: np.ndarray


@njit_inline
def pair_blocks(J1, J1d, M1, C1, J2, J2d, M2, C2, mode: int, threshold: float):
    """(master inverse, slave inverse, Split, master damped, slave damped) at one state.

    Each inverse is damped when its Jacobian's smallest singular value is below
    ``threshold`` [m/rad] (:func:`~teleop.jit.task_inverse.gram_damping`).
    """
    lam1, lam2 = gram_damping(J1, threshold), gram_damping(J2, threshold)
    inv1 = task_inverse(J1, J1d, M1, C1, mode, lam1)
    inv2 = task_inverse(J2, J2d, M2, C2, mode, lam2)
    A, B = inv1.Mb, inv2.Mb
    ML = A + B
    ML_inv = spd_inverse(ML)
    Phi = matmul(ML_inv, B)
    Psi = np.eye(A.shape[0]) - Phi
    Phid = matmul(ML_inv, matmul(inv2.Mb_dot, Psi) - matmul(inv1.Mb_dot, Phi))
    ME = symmetrize(matmul(A, Phi))
    return inv1, inv2, Split(Phi, Psi, Phid, ML, ME), lam1 > 0.0, lam2 > 0.0


@njit_inline
def locked_velocity(Phi, Psi, xd1, xd2) -> np.ndarray:
    """xL_dot = Psi x1_dot + Phi x2_dot [m/s], eq. (23)."""
    return matvec(Psi, xd1) + matvec(Phi, xd2)


@njit_inline
def s_inv_locked(Jinv1, Jinv2, wL):
    """S_inv [wL; 0] = (J1^-1 wL, J2g wL): the locked columns of S_inv."""
    return matvec(Jinv1, wL), matvec(Jinv2, wL)


@njit_inline
def s_inv_shape(Jinv1, Jinv2, Phi, Psi, wE):
    """S_inv [0; wE] = (J1^-1 Phi wE, -J2g Psi wE): the shape columns of S_inv."""
    return matvec(Jinv1, matvec(Phi, wE)), -matvec(Jinv2, matvec(Psi, wE))


@njit_inline
def s_inv_t_locked(Jinv1, Jinv2, t1, t2) -> np.ndarray:
    """Locked rows of S_inv^T [t1; t2]: J1^-T t1 + J2g^T t2 (eq. 28 for forces)."""
    return matvec_t(Jinv1, t1) + matvec_t(Jinv2, t2)


@njit_inline
def s_inv_t_shape(Jinv1, Jinv2, Phi, Psi, t1, t2) -> np.ndarray:
    """Shape rows of S_inv^T [t1; t2]: Phi^T J1^-T t1 - Psi^T J2g^T t2 (eq. 29 for forces)."""
    return matvec_t(Phi, matvec_t(Jinv1, t1)) - matvec_t(Psi, matvec_t(Jinv2, t2))


@njit_inline
def s_t_apply(J1, J2, Phi, Psi, tau_L, tau_E):
    """S^T [tau_L; tau_E] as (J1^T (Psi^T tau_L + tau_E), J2^T (Phi^T tau_L - tau_E)) [N m]."""
    return (
        matvec_t(J1, matvec_t(Psi, tau_L) + tau_E),
        matvec_t(J2, matvec_t(Phi, tau_L) - tau_E),
    )


@njit_inline
def s_dot_locked(J1, J1d, J2, J2d, Phi, Psi, Phid, u1, u2) -> np.ndarray:
    """Locked rows of Sdot [u1; u2]: (Psi J1d - Phid J1) u1 + (Phid J2 + Phi J2d) u2."""
    a = matvec(Psi, matvec(J1d, u1)) - matvec(Phid, matvec(J1, u1))
    return a + (matvec(Phid, matvec(J2, u2)) + matvec(Phi, matvec(J2d, u2)))


@njit_inline
def s_dot_shape(J1d, J2d, u1, u2) -> np.ndarray:
    """Shape rows of Sdot [u1; u2]: J1d u1 - J2d u2."""
    return matvec(J1d, u1) - matvec(J2d, u2)


@njit_inline
def cbar_locked(C1, C2, Jinv1, Jinv2, J1, J1d, J2, J2d, Phi, Psi, Phid, ML, u1, u2):
    """Locked rows of Cbar w for u = S_inv w, eq. (27) [N]."""
    c = s_inv_t_locked(Jinv1, Jinv2, matvec(C1, u1), matvec(C2, u2))
    return c - matvec(ML, s_dot_locked(J1, J1d, J2, J2d, Phi, Psi, Phid, u1, u2))


@njit_inline
def cbar_shape(C1, C2, Jinv1, Jinv2, J1d, J2d, Phi, Psi, ME, u1, u2) -> np.ndarray:
    """Shape rows of Cbar w for u = S_inv w, eq. (27) [N]."""
    c = s_inv_t_shape(Jinv1, Jinv2, Phi, Psi, matvec(C1, u1), matvec(C2, u2))
    return c - matvec(ME, s_dot_shape(J1d, J2d, u1, u2))


@njit_inline
def null_torque(J, Jinv, N, v, tau_n, damping) -> np.ndarray:
    """N (tau_n - D v_N) [N m], v_N = (I - Jinv J) v the self-motion velocity, eq. (37).

    ``damping`` is the diagonal of D [N m s/rad], of length n or 1 (the same on every joint).
    """
    v_null = v - matvec(Jinv, matvec(J, v))
    return matvec(N, tau_n - damping * v_null)
