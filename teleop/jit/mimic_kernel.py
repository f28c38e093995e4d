"""Compiled maps between a mimic model and its independent-joint twin (see MimicExpansion).

Results are written into arrays the caller passes (returning arrays from compiled code costs
more than the arithmetic here). The congruence G^T X G and the column map J G are written
once, in the private helpers, and used by the entry points.
"""

from __future__ import annotations

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matmul, matmul_tn, matvec, matvec_t


@njit
def _congruent(G, X):
    """G^T X G."""
    return matmul_tn(G, matmul(X, G))


@njit
def expand(A, b, G, q, v, q_e, v_e) -> None:
    """Twin coordinates q_e = A q + b, v_e = G v, written into q_e and v_e."""
    q_e[:] = matvec(A, q) + b
    v_e[:] = matvec(G, v)


@njit
def reduce_dynamics(G, M, C, J, Jd, v_e, M_out, C_out, J_out, Jd_out, xdot_out) -> None:
    """Constrained G^T M G, G^T C G, J G, Jd G and J v_e from the twin's M, C, J, Jdot."""
    M_out[:, :] = _congruent(G, M)
    C_out[:, :] = _congruent(G, C)
    J_out[:, :] = matmul(J, G)
    Jd_out[:, :] = matmul(Jd, G)
    xdot_out[:] = matvec(J, v_e)


@njit
def congruent(G, X, out) -> None:
    """G^T X G (a twin's M or C in the mimic model's coordinates), written into out."""
    out[:, :] = _congruent(G, X)


@njit
def columns(J, G, out) -> None:
    """J G (a twin's Jacobian or its time variation on the mimic model's dofs) into out."""
    out[:, :] = matmul(J, G)


@njit
def generalized(G, f, out) -> None:
    """G^T f (a twin's generalized force on the mimic model's dofs), written into out."""
    out[:] = matvec_t(G, f)
