"""Compiled maps between a mimic model and its independent-joint twin (see MimicExpansion).

Results are written into arrays the caller passes (returning arrays from compiled code costs
more than the arithmetic here).
"""

from __future__ import annotations

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matmul, matmul_tn, matvec


@njit
def expand(A, b, G, q, v, q_e, v_e) -> None:
    """Twin coordinates q_e = A q + b, v_e = G v, written into q_e and v_e."""
    q_e[:] = matvec(A, q) + b
    v_e[:] = matvec(G, v)


@njit
def reduce_dynamics(G, M, C, J, Jd, v_e, M_out, C_out, J_out, Jd_out, xdot_out) -> None:
    """Constrained G^T M G, G^T C G, J G, Jd G and J v_e from the twin's M, C, J, Jdot."""
    M_out[:, :] = matmul_tn(G, matmul(M, G))
    C_out[:, :] = matmul_tn(G, matmul(C, G))
    J_out[:, :] = matmul(J, G)
    Jd_out[:, :] = matmul(Jd, G)
    xdot_out[:] = matvec(J, v_e)
