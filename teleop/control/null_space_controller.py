"""The slave's null-space controller, eqs. (37)-(38): its secondary task and gains."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from teleop.control.gains import NullSpaceGains
from teleop.control.null_space_tank import NullSpaceTank
from teleop.control.secondary.secondary_task import SecondaryTask
from teleop.robot.robot_state import RobotState


class NullSpaceController:
    """tau_null = N (-K_null grad g - D_null v_N), added to the slave's torque, eq. (37).

    N is the projector of the decomposition's variant (I - J2+ J2 in ``paper``,
    I - J2^T J2bar^T in ``consistent``). The damping on the self-motion velocity
    v_N = (I - J2g J2) v is not in the paper: without it the self-motion driven by the
    gradient term is undamped. With the consistent projector its power is
    -v_N^T D v_N <= 0. This object gives the gradient term (the task is evaluated in
    Python); the projection and the damping are the compiled law's
    (:meth:`teleop.decomposition.TaskInverse.null_torque` for a law in Python).

    Args:
        task: The secondary task g(q).
        gain: Diagonal of K_null (n2,) or a scalar.
        damping: Diagonal of D_null (n2,) or a scalar [N m s/rad].
        angles: q -> joint coordinates (nv,) that the task is a function of (default q;
            ``robot.angles`` for arms with continuous joints).
        tank: An energy tank guarding the gradient term (``null_space.passivity = "tank"``,
            :mod:`teleop.control.null_space_tank`), or None (the law as printed).
    """

    def __init__(
        self,
        task: SecondaryTask,
        gain: float | np.ndarray = 1.0,
        damping: float | np.ndarray = 0.0,
        angles: Callable[[np.ndarray], np.ndarray] | None = None,
        tank: NullSpaceTank | None = None,
    ):
        self.task = task
        self.angles = angles
        self.tank = tank
        self.gains = NullSpaceGains(gain, damping)

    def gradient_torque(self, state: RobotState) -> np.ndarray:
        """The unprojected gradient term -K_null grad g(q) (n2,) [N m], eq. (38)."""
        theta = state.q if self.angles is None else self.angles(state.q)
        return -self.gains.gain * self.task.gradient(theta)
