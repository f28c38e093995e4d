"""Compiled forward dynamics and energy from an already computed M, C and g (entry points)."""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.joint_dynamics import acceleration
from teleop.jit.small_matrix import quadratic_form, spd_solve


@njit
def joint_acceleration(M, C, g, v, tau):
    """Joint acceleration M^-1 (tau - C v - g) [rad/s^2], eq. (1) solved by Cholesky."""
    return acceleration(M, C, g, v, tau)


@njit
def inertia_solve(M: np.ndarray, b: np.ndarray) -> np.ndarray:
    """M^-1 b for a joint inertia M (symmetric positive definite), by Cholesky."""
    return spd_solve(M, b)


@njit
def kinetic_energy(M: np.ndarray, v: np.ndarray) -> float:
    """Kinetic energy 1/2 v^T M v [J], eq. (16)."""
    return 0.5 * quadratic_form(M, v)
