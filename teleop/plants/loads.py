"""The external forces on the arms, written once: the scripted hand's and the environment's.

Each is an :data:`~teleop.plants.plant.ExternalForce`: a callable of time t [s] and an arm's
task kinematics (``x``, ``xdot``, ``J``, ``R``) returning an
:class:`~teleop.plants.plant.ExternalLoad`. The simulator's tick and every integrator stage
call the same callable, so the forces at a state are computed in this one place.
"""

from __future__ import annotations

from typing import Any

from teleop.environment.environment import Environment
from teleop.operator.impedance_operator import ImpedanceOperator
from teleop.plants.plant import ExternalLoad


class HandLoad:
    """The scripted hand on the master: tau_h = J1^T [f_h; m_h] [N m].

    Args:
        operator: The hand's impedance along its path.
    """

    def __init__(self, operator: ImpedanceOperator):
        self.operator = operator

    def __call__(self, t: float, kin: Any) -> ExternalLoad:
        """The hand's joint torque at time t [s] on the master at ``kin`` (no task force)."""
        return ExternalLoad(self.operator.joint_torque(t, kin.x, kin.xdot, kin.J, kin.R), None)


class EnvironmentLoad:
    """The environment on the slave: f_e on the position coordinates, tau_e = J2^T f_e, (52).

    Args:
        environment: The walls (or any :class:`Environment`).
    """

    def __init__(self, environment: Environment):
        self.environment = environment

    def __call__(self, t: float, kin: Any) -> ExternalLoad:
        """The joint torque [N m] and task force f_e [N] on the slave at ``kin``."""
        k = len(kin.x)
        tau, f = self.environment.load(kin.x, kin.xdot[:k], kin.J[:k])
        return ExternalLoad(tau, f)
