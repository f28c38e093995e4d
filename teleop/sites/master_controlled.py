"""`MasterControlledSplit`: the split loop, the controller at the master site (docs/delay.md, 7).

The mirror of :class:`~teleop.sites.split_controller.SplitController`. One control tick at
time t = k dt: the slave site senses and sends its state packet (its state, the environment
torque); the master site runs the observer and the controller on its own current state and
the newest slave state packet, applies tau1 at once and sends the slave's task force f2; the
slave site applies J2^T f2 + tau_null + g2 from the newest command packet, with its own
current state. With an ideal link at the control rate every packet arrives at the tick it is
sent, so the torques are those of the run without a link. The simulator calls it like a
:class:`~teleop.control.teleop_controller.TeleopController`. The tick is
:class:`~teleop.sites.split_loop.SplitLoop`'s; this class says what each site is asked
and how the output is joined.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.control.teleop_controller import ControlOutput
from teleop.link.packet import Packet
from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import task_error
from teleop.sites.commanded_slave_site import CommandedSlaveSite, SlaveAction
from teleop.sites.controller_master_site import ControllerMasterSite, ControllerStep
from teleop.sites.split_loop import SplitLoop


class CommandRecord(NamedTuple):
    """The link's books after a tick with the controller at the master (the log's link columns).

    The scalars as in :class:`~teleop.sites.split_controller.LinkRecord`; W_link books the
    controller site's port as f2_held . xdot2_used and the slave's as -f2 . xdot2 [J], and
    H_master is the controller site's tank.

    Attributes:
        f1_k: Task force of the master torque applied (m,) [N], J1^T f1_k = tau1 - g1, in the
            master's own task coordinates: the force the hand felt (no link between them).
        f2_k: Task force the slave site applied after its passivity layer (m,) [N], in the
            slave's task coordinates.
        xE_delayed: The coordination error the controller saw, x1(t) - x2(t - delay) (m,)
            [m] (mapped; the output's xE is the true x1(t) - x2(t)).
    """

    W_link: float
    E_pc: float
    H_master: float
    H_slave: float
    f1_k: np.ndarray
    f2_k: np.ndarray
    xE_delayed: np.ndarray


class MasterControlledSplit(SplitLoop):
    """The two sites joined by a link, the controller at the master, tick by tick.

    Args:
        master_site: The master's site (observer, controller, passivity layer).
        slave_site: The slave's site (null-space law, passivity layer).
        link: The two one-way channels.
    """

    Record = CommandRecord
    controller_at = 0
    master_site: ControllerMasterSite
    slave_site: CommandedSlaveSite

    def start(self, q1, v1, q2, v2) -> None:
        """Reset both sites and the link's books at the initial state."""
        self.master_state = self.master_site.start(q1, v1, q2, v2)
        self.slave_site.start()
        self._restart()

    def _sense(self, t: float, k: int, s1: RobotState, s2: RobotState, tau_e, dt: float,
               tau_h_true, ready: bool) -> Packet:  # fmt: skip
        """The slave's state packet (its state, the environment torque)."""
        return self.slave_site.sense(t, k, s2, tau_e, ready)

    def _decide(self, packet: Packet | None, s1: RobotState, s2: RobotState, tau_e, dt: float,
                tau_h_true) -> tuple[ControllerStep, np.ndarray, float]:  # fmt: skip
        """The master site's step, its force f2 and its port power f2_held . xdot2_used.

        The power is numpy's dot (the runs' bits; the slave site's is its compiled kernel's).
        """
        step = self.master_site.control(packet, s1, dt, tau_h_true, self._clutch)
        return step, step.f2, float(step.f2_held @ step.xdot2_used)

    def _output(self, step: ControllerStep, act: SlaveAction, energy_J: float,
                s1: RobotState, s2: RobotState) -> ControlOutput:  # fmt: skip
        """The controller's output with the slave torque applied and the true error."""
        out = step.out
        self._book(energy_J, step.f1, act.f2, out.xE)
        s1m = out.mapped_master
        xE = task_error(s1m.x, s1m.R, s2.x, s2.R)
        saturated = step.master_saturated or act.saturated
        return out.with_slave_side(act.tau2, act.tau_null, s2, xE, saturated)
