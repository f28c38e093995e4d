"""`TeleopController`: one control step of the decomposed bilateral loop."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from teleop.control.locked_controller import LockedController
from teleop.control.null_space_controller import NullSpaceController
from teleop.control.shape_controller import ShapeController
from teleop.decomposition.passive_decomposition import Decomposition, PassiveDecomposition
from teleop.observer.human_torque_observer import HumanTorqueObserver
from teleop.robot.robot import Robot
from teleop.robot.robot_state import RobotState


@dataclass(frozen=True)
class ControlOutput:
    """What one control step computed.

    Attributes:
        tau1: Master joint torque to apply (n1,) [N m].
        tau2: Slave joint torque to apply (n2,) [N m].
        tau_L: Locked-system force (m,) [N], eq. (35).
        tau_E: Shape-system force (m,) [N], eq. (32).
        tau_null: Projected null-space torque (n2,) [N m], eq. (37).
        tau_h_used: Human joint torque the controller used (estimate or true) [N m].
        decomposition: The decomposition at this state.
        master: The master's state.
        slave: The slave's state.
    """

    tau1: np.ndarray
    tau2: np.ndarray
    tau_L: np.ndarray
    tau_E: np.ndarray
    tau_null: np.ndarray
    tau_h_used: np.ndarray
    decomposition: Decomposition
    master: RobotState
    slave: RobotState


class TeleopController:
    """Kinematics update, decomposition, shape/locked/null-space control, observer.

    The joint torques are ``[tau1; tau2] = S^T [tau_L; tau_E] + [0; N tau_null] + g``:
    S^T inverts eq. (29) (S S_inv = I), the null-space term is eq. (37), and g
    compensates gravity when the models have it.

    Args:
        master: The master arm (square Jacobian in the task space).
        slave: The slave arm (n2 >= task dimension).
        decomposition: The decomposition (its mode picks the inverses).
        shape: Shape controller, eq. (32).
        locked: Locked controller, eq. (35).
        null_space: Null-space controller, eqs. (37)-(38), or None.
        observer: Human-torque observer, or None to use the true human torque.
    """

    def __init__(
        self,
        master: Robot,
        slave: Robot,
        decomposition: PassiveDecomposition,
        shape: ShapeController,
        locked: LockedController | None = None,
        null_space: NullSpaceController | None = None,
        observer: HumanTorqueObserver | None = None,
    ):
        self.master, self.slave = master, slave
        self.decomposition = decomposition
        self.shape = shape
        self.locked = locked or LockedController()
        self.null_space = null_space
        self.observer = observer

    def reset(self, v1: np.ndarray) -> None:
        """Reset the observer to the master's initial velocity v1 [rad/s]."""
        if self.observer is not None:
            self.observer.reset(v1)

    def step(
        self,
        q1: np.ndarray,
        v1: np.ndarray,
        q2: np.ndarray,
        v2: np.ndarray,
        tau_e: np.ndarray,
        dt: float,
        tau_h_true: np.ndarray | None = None,
    ) -> ControlOutput:
        """One control tick.

        Args:
            q1: Master joint configuration [rad].
            v1: Master joint velocity [rad/s].
            q2: Slave joint configuration [rad].
            v2: Slave joint velocity [rad/s].
            tau_e: Measured environment joint torque on the slave (n2,) [N m].
            dt: Control period [s] (the observer integrates over it).
            tau_h_true: True human joint torque; used when there is no observer.
        """
        s1, s2 = self.master.update(q1, v1), self.slave.update(q2, v2)
        return self.control(s1, s2, tau_e, dt, tau_h_true)

    def control(
        self,
        s1: RobotState,
        s2: RobotState,
        tau_e: np.ndarray,
        dt: float,
        tau_h_true: np.ndarray | None = None,
    ) -> ControlOutput:
        """One control tick from already updated states (see :meth:`step`)."""
        if self.observer is not None:
            tau_h = self.observer.update(s1, dt)
        else:
            tau_h = np.zeros(self.master.nv) if tau_h_true is None else tau_h_true
        d = self.decomposition.decompose(s1, s2)
        _, tau_fE = d.split_forces(tau_h, tau_e)
        tau_E = self.shape.torque(d, tau_fE)
        tau_L = self.locked.torque(d)
        tau1, tau2 = d.joint_torques(tau_L, tau_E)
        tau_null = (
            self.null_space.torque(s2, d.slave) if self.null_space else np.zeros(self.slave.nv)
        )
        tau1 = tau1 + s1.g
        tau2 = tau2 + tau_null + s2.g
        if self.observer is not None:
            self.observer.commit(tau1)
        return ControlOutput(tau1, tau2, tau_L, tau_E, tau_null, tau_h, d, s1, s2)
