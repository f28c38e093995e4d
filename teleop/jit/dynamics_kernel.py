"""Compiled forward dynamics from an already computed M, C and g."""

from __future__ import annotations

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matvec, spd_solve


@njit
def joint_acceleration(M, C, g, v, tau):
    """Joint acceleration M^-1 (tau - C v - g) [rad/s^2], eq. (1) solved by Cholesky."""
    return spd_solve(M, tau - matvec(C, v) - g)
