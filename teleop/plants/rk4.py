"""The classical RK4 stage loop on (q, v) and any rates integrated with them (the works).

Both plants' ``rk4`` integrators (:class:`~teleop.plants.pinocchio_plant.RK4Plant`,
:class:`~teleop.plants.mujoco_plant.MujocoPlant`) run this loop; each supplies its own
dynamics (``rates``) and its own configuration update (``integrate``: Pinocchio's or
MuJoCo's q (+) v dt). For qdd = a(t, q, v) the stages are

    stage 1:  (q, v) at t,
    stage c:  q_c = q (+) c h w_(c-1),  w_c = v + c h a_(c-1),  at t + c h,

with c = 1/2, 1/2, 1 for stages 2, 3, 4 (w_1 = v, a_c the acceleration of stage c), and the
step is

    q+ = q (+) h (w_1 + 2 w_2 + 2 w_3 + w_4)/6,   v+ = v + h (a_1 + 2 a_2 + 2 a_3 + a_4)/6,

the powers (so that their works are integrated as a further state) weighted the same way.
This module returns the weighted sums; the plant finishes the step, so that each plant keeps
its own order of the last products (bit for bit the runs of before).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

#: Stages 2-4: (c, weight), the stage's time t + c h and its weight in the sums.
STAGES = ((0.5, 2.0), (0.5, 2.0), (1.0, 1.0))

#: The rates at (t [s], q, v): the acceleration [rad/s^2] and the powers [W] (a float or an
#: array: anything with + and a product by a float), integrated as a further state.
Rates = Callable[[float, np.ndarray, np.ndarray], tuple[np.ndarray, Any]]
#: The configuration reached from q along the velocity v [rad/s] in dt [s].
Integrate = Callable[[np.ndarray, np.ndarray, float], np.ndarray]


class RK4Sums(NamedTuple):
    """The weighted sums (weights 1, 2, 2, 1) of the four stages: 6 times the mean rates.

    Attributes:
        velocity: w_1 + 2 w_2 + 2 w_3 + w_4, the stage velocities' sum [rad/s].
        acceleration: The same sum of the accelerations [rad/s^2].
        power: The same sum of the powers [W].
    """

    velocity: np.ndarray
    acceleration: np.ndarray
    power: Any


def rk4_sums(
    rates: Rates,
    integrate: Integrate,
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    h: float,
    first: tuple[np.ndarray, Any],
) -> RK4Sums:
    """The RK4 stage loop of one step of h [s] from (q [rad], v [rad/s]) at t [s].

    Args:
        rates: The dynamics, see :data:`Rates`; called at stages 2, 3 and 4.
        integrate: q (+) v dt, see :data:`Integrate`; must not write into q.
        t: Time at the start of the step [s].
        q: Configuration at t.
        v: Velocity at t [rad/s].
        h: Step [s].
        first: ``rates(t, q, v)``, stage 1 (given, so a plant can reuse what it computed).

    Returns:
        The weighted sums of the stages' velocities, accelerations and powers.
    """
    a, power = first
    w, vel_sum, acc_sum, power_sum = v, v, a, power
    for c, weight in STAGES:
        qc = integrate(q, w, c * h)
        w = v + c * h * a
        a, power = rates(t + c * h, qc, w)
        vel_sum = vel_sum + weight * w
        acc_sum = acc_sum + weight * a
        power_sum = power_sum + weight * power
    return RK4Sums(vel_sum, acc_sum, power_sum)
