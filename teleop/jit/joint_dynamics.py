"""Compiled joint-space dynamics written once, for the kernels (a helper: not called from Python).

See :mod:`teleop.jit` for why helpers and entry points are kept apart.
"""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matvec, spd_solve


@njit
def acceleration(M, C, g, v, tau) -> np.ndarray:
    """Joint acceleration M^-1 (tau - C v - g) [rad/s^2], eq. (1) solved by Cholesky."""
    return spd_solve(M, tau - matvec(C, v) - g)
