"""`MasterSite`: the haptic device's side of the split loop (docs/delay.md, section 1).

It runs the human-torque observer (it knows the torque it applied), sends its joint state
and the estimate, and applies tau1 = J1(q1)^T f1 + g1(q1) with its own current Jacobian and
gravity from the newest task force f1 it received (after its passivity layer).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.link.packet import Packet
from teleop.observer.human_torque_observer import HumanTorqueObserver
from teleop.robot.robot import Robot
from teleop.robot.robot_state import RobotState
from teleop.sites.force_port import applied_force
from teleop.sites.layouts import StateMessage, force_codec, state_codec
from teleop.sites.passivity_base import MasterPassivity


class MasterAction(NamedTuple):
    """What the master site applies in one tick.

    Attributes:
        tau1: Joint torque (n1,) [N m], gravity included, clipped to the effort limits.
        f1_rx: Task force received (m,) [N] (zero before the first packet).
        f1: Task force applied after the passivity layer (m,) [N].
        saturated: Some torque was clipped.
        power: f1 . xdot1, the power the master's port takes from the link [W].
    """

    tau1: np.ndarray
    f1_rx: np.ndarray
    f1: np.ndarray
    saturated: bool
    power: float


class MasterSite:
    """The master arm's site.

    Args:
        robot: The master arm.
        observer: The human-torque observer, or None (the true torque is sent).
        passivity: The site's passivity layer.
        effort_limit: |tau1| bound [N m], or None not to clip.
    """

    def __init__(
        self,
        robot: Robot,
        observer: HumanTorqueObserver | None,
        passivity: MasterPassivity,
        effort_limit: np.ndarray | None = None,
    ):
        self.robot, self.observer, self.passivity = robot, observer, passivity
        self.effort_limit = None if effort_limit is None else np.array(effort_limit, float)
        self._limit = np.full(robot.nv, np.inf) if effort_limit is None else self.effort_limit
        self.state_codec = None
        self.force_codec = force_codec(robot.task_dim)
        self._no_torque = np.zeros(robot.nv)

    def start(self, s1: RobotState) -> None:
        """Reset the observer at the initial state; the state packets are shaped like s1."""
        self.state_codec = state_codec(s1)
        if self.observer is not None:
            self.observer.reset(s1.v)
        self.passivity.reset()

    def sense(self, t: float, seq: int, s1: RobotState, dt: float, tau_h_true, clutch: bool,
              ready: bool) -> Packet:  # fmt: skip
        """The state packet of this tick (the observer advances to s1)."""
        if self.observer is not None:
            tau_h = self.observer.update(s1, dt)
        else:
            tau_h = self._no_torque if tau_h_true is None else tau_h_true
        energy = self.passivity.outgoing(ready)
        return Packet(seq, t, StateMessage(s1, tau_h, clutch, energy))

    def act(self, s1: RobotState, packet: Packet | None, dt: float) -> MasterAction:
        """The torque from the newest force packet (None before the first).

        tau1 = J1(q1)^T f1 + g1(q1), clipped to the effort limits (s1.g is zero without
        gravity).
        """
        tau1, f_rx, f, saturated, power = applied_force(
            self.passivity, self.robot.angles, s1, packet, s1.g, self._limit, dt
        )
        if self.observer is not None:
            self.observer.commit(tau1)
        return MasterAction(tau1, f_rx, f, saturated, power)
