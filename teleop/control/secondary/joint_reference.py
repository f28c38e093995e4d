"""Tracking a reference joint configuration: g = 1/2 sum w_k (q_k - q_ref,k)^2."""

from __future__ import annotations

import numpy as np

from teleop.control.secondary.secondary_task import SecondaryTask
from teleop.jit.angle_kernel import joint_errors


class JointReferenceTask(SecondaryTask):
    """g(q) = 1/2 e^T W e [rad^2], e = q - q_ref, W diagonal.

    The error of a continuous joint's angle is taken the short way round (within [-pi, pi)),
    so that the task never turns such a joint a full turn back to where it was.

    Args:
        q_ref: Reference joint coordinates (nv,) [rad].
        weights: Diagonal of W (default ones).
        continuous: Which coordinates are continuous joints' angles (nv,) (default: none).
    """

    name = "joint_reference"

    def __init__(
        self,
        q_ref: np.ndarray,
        weights: np.ndarray | None = None,
        continuous: np.ndarray | None = None,
    ):
        self.q_ref = np.asarray(q_ref, dtype=float)
        self.weights = np.ones_like(self.q_ref) if weights is None else np.asarray(weights, float)
        wraps = continuous is not None and bool(np.any(continuous))
        self._continuous = np.asarray(continuous, bool) if wraps else None

    def _error(self, q: np.ndarray) -> np.ndarray:
        if self._continuous is None:
            return q - self.q_ref
        return joint_errors(np.asarray(q, float), self.q_ref, self._continuous)

    def cost(self, q: np.ndarray) -> float:
        """1/2 e^T W e."""
        e = self._error(q)
        return 0.5 * float(e @ (self.weights * e))

    def gradient(self, q: np.ndarray) -> np.ndarray:
        """W e (away from the half-turn of a continuous joint, where e wraps)."""
        return self.weights * self._error(q)
