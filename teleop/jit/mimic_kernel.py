"""Compiled maps between a mimic model and its independent-joint twin (see MimicExpansion)."""

from __future__ import annotations

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matmul, matmul_tn, matvec


@njit
def expand(A, b, G, q, v):
    """Twin coordinates (q_e, v_e) = (A q + b, G v)."""
    return matvec(A, q) + b, matvec(G, v)


@njit
def reduce_dynamics(G, M, C, J, Jd):
    """Constrained (G^T M G, G^T C G, J G, Jd G) from the twin's M, C, J, Jdot."""
    return matmul_tn(G, matmul(M, G)), matmul_tn(G, matmul(C, G)), matmul(J, G), matmul(Jd, G)
