"""Compiled workspace mapping of a master task state (see WorkspaceMapping)."""

from __future__ import annotations

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matmul, matvec


@njit
def map_task_state(L, Rp, scale, offset, x, xdot, J, Jdot):
    """(o + s Rp x, L xdot, L J, L Jdot) with L = diag(s Rp, R_o R_m)."""
    return offset + scale * matvec(Rp, x), matvec(L, xdot), matmul(L, J), matmul(L, Jdot)
