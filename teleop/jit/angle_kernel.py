"""Joint-coordinate errors of the secondary tasks, the short way round for continuous joints."""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.joint_step import joint_step


@njit
def joint_errors(q: np.ndarray, q_ref: np.ndarray, continuous: np.ndarray) -> np.ndarray:
    """The errors q - q_ref [rad], an entry of a continuous joint taken the short way round.

    The rule of :func:`~teleop.jit.joint_step.joint_step`: an error outside [-pi, pi) of a
    continuous joint's angle is wrapped into it; every other entry is q - q_ref exactly.
    """
    out = np.empty(q.shape[0])
    for i in range(q.shape[0]):
        out[i] = joint_step(q[i], q_ref[i], continuous[i])
    return out
