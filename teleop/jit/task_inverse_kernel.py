"""Compiled singularity test of a task Jacobian: the damping its inverse needs (entry point)."""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matmul_nt, spd_determinant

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
