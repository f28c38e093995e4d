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
        angle_lower: Lower limits of the joint coordinates of ``RobotModel.angles`` (nv,)
            [rad or m] (default: ``lower``, for an arm whose q are its joint coordinates).
        angle_upper: Upper limits of the joint coordinates (nv,) [rad or m].
        continuous: Which joint coordinates are the angle of a continuous joint (nv,): no
            limits, and the angle wraps at +-pi (Pinocchio stores the joint as cos, sin).
    """

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray
    angle_lower: np.ndarray | None = None
    angle_upper: np.ndarray | None = None
    continuous: np.ndarray | None = None

    def __post_init__(self):
        if self.angle_lower is None:  # one coordinate per joint: q are the joint coordinates
            object.__setattr__(self, "angle_lower", self.lower)
            object.__setattr__(self, "angle_upper", self.upper)
        if self.continuous is None:
            object.__setattr__(self, "continuous", np.zeros(len(self.angle_lower), bool))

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
        angle_lower, angle_upper = np.full(model.nv, -np.inf), np.full(model.nv, np.inf)
        continuous = np.zeros(model.nv, bool)
        for joint in model.joints[1:]:
            if joint.idx_v < 0:
                continue
            if joint.nq == joint.nv == 1:
                angle_lower[joint.idx_v] = lower[joint.idx_q]
                angle_upper[joint.idx_v] = upper[joint.idx_q]
            elif joint.nq == 2 and joint.nv == 1:
                continuous[joint.idx_v] = True
        return cls(lower, upper, velocity, effort, angle_lower, angle_upper, continuous)

    def violation(self, q: np.ndarray, tol: float = 0.0) -> np.ndarray:
        """Boolean mask of the coordinates of q outside [lower - tol, upper + tol]."""
        return (q < self.lower - tol) | (q > self.upper + tol)

    @property
    def center(self) -> np.ndarray:
        """Middle of each joint coordinate's range (nv,) [rad or m]; 0 where it has none."""
        lo, hi = self.angle_lower, self.angle_upper
        finite = np.isfinite(lo) & np.isfinite(hi)
        center = np.zeros_like(lo)
        center[finite] = 0.5 * (lo[finite] + hi[finite])
        return center
