"""`SplitController`: master site, link and slave site behind the controller's interface.

One control tick at time t = k dt: the master site senses and sends its state packet; the
slave site controls on the newest state packet it has and sends the task force; the master
site applies the newest force packet it has. With an ideal link at the control rate every
packet arrives at the tick it is sent, so the torques are today's (docs/delay.md, section 1).
The simulator calls it like a :class:`~teleop.control.teleop_controller.TeleopController`.
The tick is :class:`~teleop.sites.split_loop.SplitLoop`'s; this class says what each site
is asked (the slave site runs the controller) and how the output is joined.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.control.teleop_controller import ControlOutput
from teleop.link.channel import Link
from teleop.link.packet import Packet
from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import task_error
from teleop.sites.master_site import MasterAction, MasterSite
from teleop.sites.slave_site import SlaveSite, SlaveStep
from teleop.sites.split_loop import SplitLoop


class LinkRecord(NamedTuple):
    """The link's books after a tick (the log's link columns).

    Attributes:
        W_link: Net energy the two sites have put into the link and its passivity
            controllers so far [J] (master port -f1 . xdot1, slave port f1_held . xdot1_used).
        E_pc: Energy the passivity layer dissipated [J] (TDPA: both controllers; tanks:
            overflow and the energy of packets lost or not yet credited).
        H_master: Master tank level [J] (nan without tanks).
        H_slave: Slave tank level [J] (nan without tanks).
        f1_k: Task force the master applied (m,) [N].
        xE_delayed: The coordination error the controller saw, x1(t - delay) - x2(t) (m,)
            [m] (mapped; the output's xE is the true x1(t) - x2(t)).
    """

    W_link: float
    E_pc: float
    H_master: float
    H_slave: float
    f1_k: np.ndarray
    xE_delayed: np.ndarray


class SplitController(SplitLoop):
    """The two sites joined by a link, run tick by tick in one process.

    Args:
        master_site: The master's site (observer, passivity layer).
        slave_site: The slave's site (controller, passivity layer).
        link: The two one-way channels.
    """

    Record = LinkRecord
    controller_at = 1

    def __init__(self, master_site: MasterSite, slave_site: SlaveSite, link: Link,
                 every: tuple[int, int] = (1, 1)):  # fmt: skip
        super().__init__(master_site, slave_site, link, every)
        self._mapping = slave_site.controller.mapping

    def start(self, q1, v1, q2, v2) -> None:
        """Reset both sites and the link's books at the initial state."""
        self.master_state = self.master_site.robot.update(q1, v1)
        self.master_site.start(self.master_state)
        self.slave_site.start(q1, v1, q2, v2)
        self._restart()

    def _sense(self, t: float, k: int, s1: RobotState, s2: RobotState, tau_e, dt: float,
               tau_h_true, ready: bool) -> Packet:  # fmt: skip
        """The master's state packet (the clutch flag travels in it)."""
        return self.master_site.sense(t, k, s1, dt, tau_h_true, self._clutch, ready)

    def _decide(self, packet: Packet | None, s1: RobotState, s2: RobotState, tau_e, dt: float,
                tau_h_true) -> tuple[SlaveStep, np.ndarray, float]:  # fmt: skip
        """The slave site's step, its force f1 and its port power f1_held . xdot1_used."""
        step = self.slave_site.control(packet, s2, tau_e, dt)
        return step, step.f1, step.power

    def _output(self, step: SlaveStep, act: MasterAction, energy_J: float,
                s1: RobotState, s2: RobotState) -> ControlOutput:  # fmt: skip
        """The controller's output with the master torque applied and the true error."""
        out = step.out
        self._book(energy_J, act.f1, out.xE)
        s1m = self._mapping.apply(s1)
        xE = task_error(s1m.x, s1m.R, s2.x, s2.R)
        return out.with_master_side(act.tau1, s1, xE, out.saturated or act.saturated)
