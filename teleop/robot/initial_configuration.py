"""Initial configurations away from singularities and joint limits."""

from __future__ import annotations

import numpy as np

from teleop.robot.robot import Robot


def dexterity(robot: Robot, q: np.ndarray) -> float:
    """Smallest singular value of the task Jacobian at q [m/rad]: 0 at a singularity."""
    J = robot.task_jacobian(q)
    return float(np.sqrt(max(np.linalg.eigvalsh(J @ J.T)[0], 0.0)))


def initial_configuration(
    robot: Robot, samples: int = 300, margin: float = 0.2, seed: int = 0
) -> np.ndarray:
    """A configuration well inside the joint limits with a well-conditioned task Jacobian.

    Candidates: the robot's reference posture (an SRDF's, where example-robot-data has
    one), the middle of the joint ranges, and ``samples`` deterministic random draws in
    the middle (1 - 2 margin) of each range ([-pi/2, pi/2] for unlimited joints). The
    reference posture is kept unless a candidate is more than 1.5 times as dexterous
    (:func:`dexterity`) and it lies outside the margin.

    Args:
        robot: The arm.
        samples: Random candidates to try.
        margin: Fraction of each joint range kept free at both ends.
        seed: Seed of the draws (the result is reproducible).
    """
    lo, hi = _angle_bounds(robot, margin)
    rng = np.random.default_rng(seed)
    draws = [rng.uniform(lo, hi) for _ in range(samples)]
    middle = 0.5 * (lo + hi)
    candidates = [robot.configuration(a) for a in (middle, *draws)]
    reference = robot.reference_q
    best = max(candidates, key=lambda q: dexterity(robot, q))
    ref_angles = robot.angles(reference)
    inside = bool(np.all((ref_angles >= lo) & (ref_angles <= hi)))
    if inside and 1.5 * dexterity(robot, reference) >= dexterity(robot, best):
        return reference.copy()
    return best


def _angle_bounds(robot: Robot, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """Sampling bounds (nv,) [rad] in joint coordinates: the middle of each range.

    +-pi/2 for a joint coordinate without finite limits (a continuous joint's angle).
    """
    lim = robot.limits
    lower, upper = lim.angle_lower, lim.angle_upper
    lo, hi = np.full(robot.nv, -np.pi / 2), np.full(robot.nv, np.pi / 2)
    finite = np.isfinite(lower) & np.isfinite(upper)
    span = upper[finite] - lower[finite]
    lo[finite], hi[finite] = lower[finite] + margin * span, upper[finite] - margin * span
    return lo, hi
