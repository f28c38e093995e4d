"""Joint position, velocity and effort limits, as the URDF states them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class JointLimits:
    """Limits of one arm's joints, read from the URDF through Pinocchio.

    Attributes:
        lower: Lower position limits (nq,) [rad or m]; -inf where the URDF has none.
        upper: Upper position limits (nq,) [rad or m]; +inf where the URDF has none.
        velocity: Velocity limits (nv,) [rad/s]; +inf where the URDF has none.
        effort: Effort limits (nv,) [N m]; +inf where the URDF has none.
    """

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray

    @classmethod
    def from_model(cls, model: pin.Model) -> JointLimits:
        """Read the limits stored in a Pinocchio model (zero or huge means none)."""

        def clean(values: np.ndarray, fill: float) -> np.ndarray:
            out = np.array(values, dtype=float)
            out[~np.isfinite(out) | (np.abs(out) >= 1e10)] = fill
            return out

        effort = clean(model.effortLimit, np.inf)
        velocity = clean(model.velocityLimit, np.inf)
        effort[effort <= 0.0] = np.inf
        velocity[velocity <= 0.0] = np.inf
        lower = clean(model.lowerPositionLimit, -np.inf)
        upper = clean(model.upperPositionLimit, np.inf)
        for joint in model.joints[1:]:
            if joint.nq != joint.nv and joint.idx_q >= 0:  # continuous (cos, sin): unbounded
                lower[joint.idx_q : joint.idx_q + joint.nq] = -np.inf
                upper[joint.idx_q : joint.idx_q + joint.nq] = np.inf
        none = lower >= upper
        lower[none], upper[none] = -np.inf, np.inf
        return cls(lower=lower, upper=upper, velocity=velocity, effort=effort)

    def violation(self, q: np.ndarray, tol: float = 0.0) -> np.ndarray:
        """Boolean mask of the coordinates of q outside [lower - tol, upper + tol]."""
        return (q < self.lower - tol) | (q > self.upper + tol)

    @property
    def center(self) -> np.ndarray:
        """Middle of the position range (nq,); 0 where a joint has no limits."""
        finite = np.isfinite(self.lower) & np.isfinite(self.upper)
        center = np.zeros_like(self.lower)
        center[finite] = 0.5 * (self.lower[finite] + self.upper[finite])
        return center
