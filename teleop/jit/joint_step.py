"""A joint coordinate's step over one sample, the short way round for a continuous joint.

``RobotModel.angles`` gives a continuous joint (stored by Pinocchio as cos, sin) as an angle
in (-pi, pi], so its step over a sample jumps by 2 pi where it crosses the cut. A step of a
sample is far below pi in magnitude (pi per millisecond is 3000 rad/s), so a step beyond it
is such a jump and is taken modulo 2 pi; any other step is kept as it is, to the last bit.
Helpers for compiled callers only (the energy books and the link tanks).
"""

from __future__ import annotations

import math

from teleop.jit.compile import njit_inline


@njit_inline
def joint_step(now: float, before: float, wrap: bool) -> float:
    """The step now - before [rad]; with ``wrap``, one outside [-pi, pi) wrapped into it."""
    d = now - before
    if wrap and not -math.pi <= d < math.pi:
        d = (d + math.pi) % (2.0 * math.pi) - math.pi
    return d
