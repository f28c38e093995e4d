"""`PairDynamics`: both arms' equations of motion under the operator's and the walls' forces."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.environment.environment import Environment
from teleop.operator.impedance_operator import ImpedanceOperator
from teleop.robot.robot import Robot
from teleop.robot.robot_state import RobotState


class Accelerations(NamedTuple):
    """Joint accelerations [rad/s^2] of both arms and the power of each source [W].

    Attributes:
        a1: Master acceleration (n1,).
        a2: Slave acceleration (n2,).
        power: (tau1^T v1 + tau2^T v2, tau_h^T v1, tau_e^T v2): control, human, environment.
    """

    a1: np.ndarray
    a2: np.ndarray
    power: np.ndarray


class PairDynamics:
    """M_i qdd_i + C_i v_i + g_i = tau_i + tau_ext,i for master and slave, eq. (1).

    The external torques are the scripted hand's on the master (tau_h = J1^T f_h) and the
    environment's on the slave (tau_e = J2^T f_e, on the position rows of the task).

    Args:
        master, slave: The arms.
        environment: Forces on the slave's end-effector (None: free space).
        operator: The scripted human on the master (None: hands off).
    """

    def __init__(
        self,
        master: Robot,
        slave: Robot,
        environment: Environment | None = None,
        operator: ImpedanceOperator | None = None,
    ):
        self.master, self.slave = master, slave
        self.environment = environment
        self.operator = operator

    def human(self, t: float, x1, xd1, J1, R1=None) -> np.ndarray:
        """The hand's joint torque on the master at time t [s] [N m]."""
        if self.operator is None:
            return np.zeros(self.master.nv)
        return self.operator.joint_torque(t, x1, xd1, J1, R1)

    def wall(self, x2, xd2, J2) -> tuple[np.ndarray, np.ndarray]:
        """The environment's joint torque on the slave [N m] and its task force [N]."""
        k = len(x2)
        if self.environment is None:
            return np.zeros(self.slave.nv), np.zeros(k)
        f = self.environment.force(x2, xd2[:k])
        return J2[:k].T @ f, f

    def forces(self, t: float, q1, v1, q2, v2) -> tuple[np.ndarray, np.ndarray]:
        """(tau_h, tau_e) at a state, from one Jacobian pass per arm [N m]."""
        tau_h = self.human(t, *self.master.task_kinematics(q1, v1))
        tau_e, _ = self.wall(*self.slave.task_kinematics(q2, v2)[:3])
        return tau_h, tau_e

    def accelerations(self, t: float, q1, v1, q2, v2, tau1, tau2) -> Accelerations:
        """Both arms' accelerations under the torques tau1, tau2 and the external forces."""
        tau_h, tau_e = self.forces(t, q1, v1, q2, v2)
        a1 = self.master.forward_dynamics(q1, v1, tau1 + tau_h)
        a2 = self.slave.forward_dynamics(q2, v2, tau2 + tau_e)
        return Accelerations(a1, a2, _power(tau1, tau2, tau_h, tau_e, v1, v2))

    @staticmethod
    def accelerations_at(s1: RobotState, s2: RobotState, tau1, tau2, tau_h, tau_e) -> Accelerations:
        """The same at already updated states with known external torques: no new pass."""
        a1 = s1.acceleration(tau1 + tau_h)
        a2 = s2.acceleration(tau2 + tau_e)
        return Accelerations(a1, a2, _power(tau1, tau2, tau_h, tau_e, s1.v, s2.v))


def _power(tau1, tau2, tau_h, tau_e, v1, v2) -> np.ndarray:
    return np.array([tau1 @ v1 + tau2 @ v2, tau_h @ v1, tau_e @ v2])
