"""The energy books' update of one control period, compiled (:mod:`teleop.control.energy_terms`).

W_i += tau_i^T (theta(k+1) - theta(k)) for every term i, the displacement of a continuous
joint taken the short way round (:mod:`teleop.jit.joint_step`).
"""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.joint_step import joint_step


@njit
def book_period(held, previous, theta1, theta2, wrap, works, interval) -> None:
    """Book the held term torques over the motion from ``previous`` to [theta1; theta2].

    Args:
        held: Term torques held over the period (terms, n1 + n2) [N m].
        previous: Joint coordinates at the period's start (n1 + n2,) [rad]; set to the new.
        theta1: Master joint coordinates at its end (n1,) [rad].
        theta2: Slave joint coordinates at its end (n2,) [rad].
        wrap: Take a step beyond pi the short way round (continuous joints,
            :func:`~teleop.jit.joint_step.joint_step`).
        works: Cumulative works (terms,) [J], increased by the period's.
        interval: Filled with the period's works (terms,) [J].
    """
    n1, n = theta1.shape[0], previous.shape[0]
    dq = np.empty(n)
    for j in range(n):
        now = theta1[j] if j < n1 else theta2[j - n1]
        dq[j] = joint_step(now, previous[j], wrap)
        previous[j] = now
    for i in range(held.shape[0]):
        w = 0.0
        for j in range(n):
            w += held[i, j] * dq[j]
        interval[i] = w
        works[i] += w
