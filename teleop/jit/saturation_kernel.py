"""Compiled clipping of joint torques to their effort limits."""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit


@njit
def clip_in_place(tau: np.ndarray, limit: np.ndarray) -> bool:
    """Clip tau to [-limit, limit] in place [N m]; True when some entry was clipped."""
    clipped = False
    for i in range(tau.shape[0]):
        if tau[i] > limit[i]:
            tau[i] = limit[i]
            clipped = True
        elif tau[i] < -limit[i]:
            tau[i] = -limit[i]
            clipped = True
    return clipped
