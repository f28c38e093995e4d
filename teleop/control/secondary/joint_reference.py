"""Tracking a reference joint configuration: g = 1/2 sum w_k (q_k - q_ref,k)^2."""

from __future__ import annotations

import numpy as np

from teleop.control.secondary.secondary_task import SecondaryTask


class JointReferenceTask(SecondaryTask):
    """g(q) = 1/2 (q - q_ref)^T W (q - q_ref) [rad^2], W diagonal.

    Args:
        q_ref: Reference configuration (nv,) [rad].
        weights: Diagonal of W (default ones).
    """

    name = "joint_reference"

    def __init__(self, q_ref: np.ndarray, weights: np.ndarray | None = None):
        self.q_ref = np.asarray(q_ref, dtype=float)
        self.weights = np.ones_like(self.q_ref) if weights is None else np.asarray(weights, float)

    def cost(self, q: np.ndarray) -> float:
        """1/2 (q - q_ref)^T W (q - q_ref)."""
        e = q - self.q_ref
        return 0.5 * float(e @ (self.weights * e))

    def gradient(self, q: np.ndarray) -> np.ndarray:
        """W (q - q_ref)."""
        return self.weights * (q - self.q_ref)
