"""Compiled spring-damper wall force, eqs. (51)-(52) (see :class:`teleop.environment.Wall`)."""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit


@njit
def wall_force(offsets, normals, stiffness, damping, x, xdot, f) -> None:
    """Force f [N] of a convex solid {x : n_i^T x <= offset_i} on a point at x, xdot.

    Pushes out through the face of smallest depth d_i = offset_i - n_i^T x,
    f = Ks (d n) + Kd (-(n^T xdot) n), and is zero outside or when it would pull.
    """
    dim = x.shape[0]
    best, k = np.inf, 0
    for i in range(offsets.shape[0]):
        d = offsets[i]
        for j in range(dim):
            d -= normals[i, j] * x[j]
        if d < best:
            best, k = d, i
    f[:] = 0.0
    if best <= 0.0:
        return
    rate = 0.0
    for j in range(dim):
        rate -= normals[k, j] * xdot[j]
    push = 0.0
    for j in range(dim):
        f[j] = stiffness[j] * best * normals[k, j] + damping[j] * rate * normals[k, j]
        push += normals[k, j] * f[j]
    if push <= 0.0:
        f[:] = 0.0
