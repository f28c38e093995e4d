"""`MasterControlledSplit`: the split loop, the controller at the master site (docs/delay.md, 7).

The mirror of :class:`~teleop.sites.split_controller.SplitController`. One control tick at
time t = k dt: the slave site senses and sends its state packet (its state, the environment
torque); the master site runs the observer and the controller on its own current state and
the newest slave state packet, applies tau1 at once and sends the slave's task force f2; the
slave site applies J2^T f2 + tau_null + g2 from the newest command packet, with its own
current state. With an ideal link at the control rate every packet arrives at the tick it is
sent, so the torques are those of the run without a link. The simulator calls it like a
:class:`~teleop.control.teleop_controller.TeleopController`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import task_error
from teleop.sites.commanded_slave_site import CommandedSlaveSite
from teleop.sites.controller_master_site import ControllerMasterSite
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
    master_site: ControllerMasterSite
    slave_site: CommandedSlaveSite

    @property
    def controller(self):
        """The decomposed controller (at the master site)."""
        return self.master_site.controller

    @property
    def null_space(self):
        """The controller's null-space controller (or None), applied at the slave site."""
        return self.controller.null_space

    def start(self, q1, v1, q2, v2) -> None:
        """Reset both sites and the link's books at the initial state."""
        self.master_state = self.master_site.start(q1, v1, q2, v2)
        self.slave_site.start()
        self._restart()

    def control(self, s1: RobotState, s2: RobotState, tau_e, dt: float, tau_h_true=None):
        """One tick of both sites through the link (arguments as the controller's).

        A site between its ticks holds its last step (its torque, zero-order hold) and
        sends nothing.
        """
        t, k = self._next_tick(dt)
        self.master_state = s1
        s2m, m2s = self.link.slave_to_master, self.link.master_to_slave
        master, slave = self.master_site, self.slave_site
        m_due, s_due = self._due(k)
        dt_m, dt_s = self.every[0] * dt, self.every[1] * dt
        energy = 0.0
        if s_due:
            s2m.send(t, slave.sense(t, k, s2, tau_e, s2m.ready(t)))
        if m_due:
            step = master.control(s2m.receive(t), s1, dt_m, tau_h_true, self._clutch)
            m2s.send(t, master.packet(t, k, step.f2, m2s.ready(t)))
            energy += float(step.f2_held @ step.xdot2_used) * dt_m
        else:
            step = self._held[0]
        if s_due:
            act = slave.act(s2, m2s.receive(t), dt_s)
            energy -= act.power * dt_s
        else:
            act = self._held[1]
        self._held = (step, act)
        out = step.out
        self._book(energy, step.f1, act.f2, out.xE)
        s1m = out.mapped_master
        xE = task_error(s1m.x, s1m.R, s2.x, s2.R)
        saturated = step.master_saturated or act.saturated
        return out.with_slave_side(act.tau2, act.tau_null, s2, xE, saturated)

    def energy_columns(self) -> tuple[tuple[str, str], ...]:
        """The controller's energy columns (its works by term, as the master site sees them)."""
        return self.controller.energy_columns()
