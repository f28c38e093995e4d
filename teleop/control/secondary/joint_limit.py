"""Joint-limit avoidance: keep each joint near the middle of its range."""

from __future__ import annotations

import numpy as np

from teleop.control.secondary.secondary_task import SecondaryTask
from teleop.robot.joint_limits import JointLimits


class JointLimitTask(SecondaryTask):
    """g(q) = 1/(2n) sum_k ((q_k - c_k) / (u_k - l_k))^2 over joints with finite limits.

    The classic distance-from-mid-range criterion (Liegeois); dimensionless.

    Args:
        limits: The arm's joint limits.
    """

    name = "joint_limits"

    def __init__(self, limits: JointLimits):
        lo, hi = limits.angle_lower, limits.angle_upper  # of the joint coordinates (nv,)
        finite = np.isfinite(lo) & np.isfinite(hi)
        self.center = limits.center
        span = np.where(finite, hi - lo, 1.0)
        self.scale = np.where(finite, 1.0 / span, 0.0)
        self.n = max(int(finite.sum()), 1)

    def cost(self, q: np.ndarray) -> float:
        """Normalized squared distance from mid-range."""
        e = (q - self.center) * self.scale
        return float(e @ e) / (2 * self.n)

    def gradient(self, q: np.ndarray) -> np.ndarray:
        """(q - c) / (u - l)^2 / n."""
        return (q - self.center) * self.scale**2 / self.n
