"""Spring-damper walls, eqs. (51)-(52): a convex solid region bounded by planes."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from teleop.environment.environment import Environment
from teleop.errors import ConfigError
from teleop.jit.wall_kernel import wall_force


class Wall(Environment):
    """A solid convex region {x : n_i^T (x - p_i) <= 0 for all faces i}.

    Inside it the end-effector is pushed out through the nearest face, with normal n
    (unit, pointing out of the solid), depth d = -n^T (x - p) and depth rate
    d_dot = -n^T xdot:

        f = Ks (d n) + Kd (d_dot n),   eq. (51) with x* = d n,

    and f is dropped when it would pull (n^T f < 0): a wall pushes and never pulls.

    Args:
        faces: (point [m], outward normal) per bounding plane.
        stiffness: Diagonal of Ks (m,) or a scalar [N/m].
        damping: Diagonal of Kd (m,) or a scalar [N s/m].
    """

    def __init__(
        self,
        faces: Sequence[tuple[Sequence[float], Sequence[float]]],
        stiffness: float | Sequence[float],
        damping: float | Sequence[float] = 0.0,
    ):
        if not faces:
            raise ConfigError("a wall needs at least one face (point, normal)")
        self.points = np.array([np.asarray(p, float) for p, _ in faces])
        normals = np.array([np.asarray(n, float) for _, n in faces])
        norms = np.linalg.norm(normals, axis=1)
        if np.any(norms == 0) or self.points.shape != normals.shape:
            raise ConfigError("wall faces need a point and a non-zero normal of the same size")
        self.normals = normals / norms[:, None]
        self.stiffness = np.asarray(stiffness, dtype=float)
        self.damping = np.asarray(damping, dtype=float)
        self._offsets = np.einsum("ij,ij->i", self.normals, self.points)
        dim = self.points.shape[1]
        self._ks = np.broadcast_to(self.stiffness, (dim,)).astype(float)
        self._kd = np.broadcast_to(self.damping, (dim,)).astype(float)

    @property
    def dim(self) -> int:
        """Dimension of the space the wall lives in."""
        return self.points.shape[1]

    def force(self, x: np.ndarray, xdot: np.ndarray) -> np.ndarray:
        """Wall force f (m,) [N] on the end-effector (compiled, :func:`wall_force`)."""
        f = np.empty(len(x))
        wall_force(self._offsets, self.normals, self._ks, self._kd, x, xdot, f)
        return f
