"""Compiled maps between a mimic model and its independent-joint twin (see MimicExpansion)."""

from __future__ import annotations

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matmul, matmul_tn, matvec


@njit
def expand(A, b, G, q, v):
    """Twin coordinates (q_e, v_e) = (A q + b, G v)."""
    return matvec(A, q) + b, matvec(G, v)


@njit
def reduce_dynamics(G, M, C, J, Jd, v_e):
    """Constrained (G^T M G, G^T C G, J G, Jd G, J v_e) from the twin's M, C, J, Jdot."""
    MG, CG = matmul(M, G), matmul(C, G)
    return matmul_tn(G, MG), matmul_tn(G, CG), matmul(J, G), matmul(Jd, G), matvec(J, v_e)
