"""Generalized inverses of a task Jacobian and the task inertia each induces (helpers).

The two variants of the decomposition differ only here (``docs/decomposition.md``):

* :data:`PAPER`, the paper's Moore-Penrose inverse ``J+ = J^T G^-1``, ``G = J J^T`` (eq. 9),
  task inertia ``Mb = J+^T M J+`` (eqs. 21-22), null-space projector ``I - J+ J`` (eq. 37);
  ``dJ+/dt = (I - J+ J) Jdot^T G^-1 - J+ Jdot J+`` and ``dMb/dt = P + P^T + J+^T Mdot J+``
  with ``P = (dJ+/dt)^T M J+``.
* :data:`CONSISTENT`, the inertia-weighted inverse ``Jbar = M^-1 J^T Lambda``,
  ``Lambda = (J M^-1 J^T)^-1 = Mb``, projector ``I - J^T Jbar^T``, and
  ``dLambda/dt = -Lambda Jdot Jbar - (Lambda Jdot Jbar)^T + Jbar^T Mdot Jbar``.

For a square Jacobian both are ``J^-1`` and ``Mb = J^-T M J^-1``. ``Mdot = C + C^T``.

Near a singularity the inverse is damped (Nakamura-Hanafusa): when the smallest singular value
sigma of J falls below ``threshold`` [m/rad], lambda^2 = (1 - (sigma / threshold)^2)
threshold^2 is added to the Gram matrix before inverting (scaled by the mean inverse inertia in
the consistent variant, to keep units); the right inverse is then only approximate.

Helpers for the compiled kernels, not called from Python (see :mod:`teleop.jit`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.small_matrix import (
    matmul,
    matmul_nt,
    matmul_tn,
    spd_determinant,
    spd_inverse,
    symmetric_eigenvalues,
    symmetrize,
)

PAPER, CONSISTENT = 0, 1
"""Codes of the two variants: Euclidean J+ (the paper's) and inertia-weighted Jbar."""


class ArmInverse(NamedTuple):
    """One arm's right inverse and what the decomposition needs of it (see the module).

    Attributes:
        Jinv: Right inverse (n, m), J Jinv = I away from singularities.
        Mb: Task-space inertia (m, m) [kg].
        Mb_dot: Its time derivative along the state's velocity [kg/s].
        N: Null-space projector (n, n) applied to joint torques, eq. (37).
    """

    Jinv: np.ndarray
    Mb: np.ndarray
    Mb_dot: np.ndarray
    N: np.ndarray


@njit
def gram_damping(J: np.ndarray, threshold: float) -> float:
    """Damping lambda^2 for the Gram matrix G = J J^T: 0 away from singularities.

    sigma^2 is the smallest eigenvalue of G. Its cheap lower bound det(G) / trace(G)^(m-1)
    decides most ticks (no damping when it is at least threshold^2); only when the bound is
    inconclusive is the eigenvalue computed (:func:`symmetric_eigenvalues`).
    """
    if threshold <= 0.0:
        return 0.0
    t2 = threshold * threshold
    G = matmul_nt(J, J)
    m = G.shape[0]
    trace = 0.0
    for i in range(m):
        trace += G[i, i]
    if m == 1:
        sigma2 = trace
    elif spd_determinant(G) >= t2 * trace ** (m - 1):
        return 0.0
    else:
        sigma2 = max(symmetric_eigenvalues(G)[0], 0.0)
    return 0.0 if sigma2 >= t2 else (1.0 - sigma2 / t2) * t2


@njit
def task_inverse(J, Jd, M, C, mode: int, lam2: float) -> ArmInverse:
    """One arm's :class:`ArmInverse` in the variant ``mode`` (see the module).

    Args:
        J: Task Jacobian (m, n).
        Jd: Its time derivative.
        M: Joint inertia (n, n) [kg m^2].
        C: Coriolis matrix (n, n), Mdot = C + C^T.
        mode: PAPER or CONSISTENT.
        lam2: Damping lambda^2 added to the Gram matrix (0 away from singularities).
    """
    m, n = J.shape
    Mdot = C + C.T
    eye = np.eye(n)
    if mode == PAPER:
        G = matmul_nt(J, J) + lam2 * np.eye(m)
        G_inv = spd_inverse(G)
        Jinv = matmul_tn(J, G_inv)
        N = eye - matmul(Jinv, J)
        Jinv_dot = matmul(matmul_nt(N, Jd), G_inv) - matmul(matmul(Jinv, Jd), Jinv)
        MJ = matmul(M, Jinv)
        Mb = symmetrize(matmul_tn(Jinv, MJ))
        P = matmul_tn(Jinv_dot, MJ)
        Mb_dot = P + P.T + matmul_tn(Jinv, matmul(Mdot, Jinv))
        return ArmInverse(Jinv, Mb, Mb_dot, N)
    M_inv = spd_inverse(M)
    Y = matmul_nt(M_inv, J)
    G = matmul(J, Y)
    if lam2 > 0.0:  # damping scaled by the mean inverse inertia, to keep units
        G = G + lam2 * np.trace(M_inv) / n * np.eye(m)
    Lam = spd_inverse(G)
    Jbar = matmul(Y, Lam)
    P = matmul(matmul(Lam, Jd), Jbar)
    Mb_dot = -P - P.T + matmul_tn(Jbar, matmul(Mdot, Jbar))
    N = eye - matmul(Jbar, J).T  # I - J^T Jbar^T
    return ArmInverse(Jbar, Lam, Mb_dot, N)
