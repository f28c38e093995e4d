"""Compiled workspace mapping of a master task state (see WorkspaceMapping)."""

from __future__ import annotations

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matmul, matvec


@njit
def map_task_state(L, Rp, scale, offset, x, xdot, J, Jdot, x_out, xdot_out, J_out, Jd_out):
    """Mapped task state into the outputs: o + s Rp x, L xdot, L J, L Jdot, L = diag(s Rp, R)."""
    x_out[:] = offset + scale * matvec(Rp, x)
    xdot_out[:] = matvec(L, xdot)
    J_out[:, :] = matmul(L, J)
    Jd_out[:, :] = matmul(L, Jdot)
