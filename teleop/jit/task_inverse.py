"""Compiled twin of :mod:`teleop.decomposition.task_inverse` (same formulas, same results).

A helper for the compiled control step (not called from Python; see :mod:`teleop.jit`).
``mode`` is :data:`PAPER` (Euclidean inverse J+, eq. 9) or :data:`CONSISTENT`
(inertia-weighted Jbar, NOTES.md 8); see that module for the derivations.
"""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.small_matrix import (
    matmul,
    matmul_nt,
    matmul_tn,
    spd_determinant,
    spd_inverse,
    symmetrize,
)

PAPER, CONSISTENT = 0, 1
INCONCLUSIVE = -1.0


@njit
def gram_damping(J: np.ndarray, threshold: float) -> float:
    """lambda^2 for G = J J^T, or :data:`INCONCLUSIVE` when the eigenvalue is needed.

    Same rule as ``JacobianInverse.damping``: no damping when det(G) >= t^2 trace(G)^(m-1),
    a lower bound of the smallest eigenvalue; otherwise the caller computes the eigenvalue.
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
        return 0.0 if trace >= t2 else (1.0 - trace / t2) * t2
    if spd_determinant(G) >= t2 * trace ** (m - 1):
        return 0.0
    return INCONCLUSIVE


@njit
def task_inverse(J, Jd, M, C, mode: int, lam2: float):
    """(Jinv, Mb, Mb_dot, N) of one arm: right inverse, task inertia, its rate, projector.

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
        return Jinv, Mb, Mb_dot, N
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
    return Jbar, Lam, Mb_dot, N
