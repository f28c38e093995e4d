"""`SplitController`: master site, link and slave site behind the controller's interface.

One control tick at time t = k dt: the master site senses and sends its state packet; the
slave site controls on the newest state packet it has and sends the task force; the master
site applies the newest force packet it has. With an ideal link at the control rate every
packet arrives at the tick it is sent, so the torques are today's (docs/delay.md, section 1).
The simulator calls it like a :class:`~teleop.control.teleop_controller.TeleopController`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.control.teleop_controller import ControlOutput
from teleop.link.channel import Link
from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import task_error
from teleop.sites.master_site import MasterSite
from teleop.sites.slave_site import SlaveSite


class LinkRecord(NamedTuple):
    """The link's books after a tick (the log's link columns).

    Attributes:
        W_link: Net energy the two sites have put into the link and its passivity
            controllers so far [J] (master port -f1 . xdot1, slave port f1 . xdot1_used).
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


class SplitController:
    """The two sites joined by a link, run tick by tick in one process.

    Args:
        master_site: The master's site (observer, passivity layer).
        slave_site: The slave's site (controller, passivity layer).
        link: The two one-way channels.
    """

    def __init__(self, master_site: MasterSite, slave_site: SlaveSite, link: Link):
        self.master_site, self.slave_site, self.link = master_site, slave_site, link
        self._mapping = slave_site.controller.mapping
        self.master_state: RobotState | None = None
        self._last: tuple | None = None
        self._clutch = False
        self._k = 0
        self._W = 0.0

    @property
    def null_space(self):
        """The slave controller's null-space controller (or None)."""
        return self.slave_site.controller.null_space

    def start(self, q1, v1, q2, v2) -> None:
        """Reset both sites and the link's books at the initial state."""
        self.master_state = self.master_site.robot.update(q1, v1)
        self.master_site.start(self.master_state)
        self.slave_site.start(q1, v1, q2, v2)
        self._clutch, self._k, self._W = False, 0, 0.0

    def set_clutch(self, pressed: bool) -> None:
        """Press or release the clutch; the flag travels in the master's state packet."""
        self._clutch = bool(pressed)

    def control(self, s1: RobotState, s2: RobotState, tau_e, dt: float, tau_h_true=None):
        """One tick of both sites through the link (arguments as the controller's)."""
        k = self._k
        t, self._k = k * dt, k + 1
        self.master_state = s1
        m2s, s2m = self.link.master_to_slave, self.link.slave_to_master
        master, slave = self.master_site, self.slave_site
        m2s.send(t, master.sense(t, k, s1, dt, tau_h_true, self._clutch, m2s.ready(t)))
        step = slave.control(m2s.receive(t), s2, tau_e, dt)
        s2m.send(t, slave.packet(t, k, step.f1, s2m.ready(t)))
        act = master.act(s1, s2m.receive(t), dt)
        self._W += (step.power - act.power) * dt
        out: ControlOutput = step.out
        s1m = self._mapping.apply(s1)
        self._last = (self._W, act.f1, out.xE)
        xE = task_error(s1m.x, s1m.R, s2.x, s2.R)
        return out.with_master_side(act.tau1, s1, xE, out.saturated or act.saturated)

    def energy_columns(self) -> tuple[tuple[str, str], ...]:
        """The slave site's controller's energy columns (its works by term, as it sees them)."""
        return self.slave_site.controller.energy_columns()

    def log_groups(self) -> tuple[tuple[str, int, str, bool], ...]:
        """The log columns a split run adds: (name, size, unit, scalar) in :meth:`log_row` order."""
        robot = self.master_site.robot
        m = robot.task_dim
        task = "m, rad" if m > len(robot.task.position_rows) else "m"
        scalars = [(name, 1, "J", True) for name in ("W_link", "E_pc", "H_master", "H_slave")]
        return (
            *scalars,
            ("f1_k", m, "N" if task == "m" else "N, N m", False),
            ("xE_delayed", m, task, False),
        )

    @property
    def record(self) -> LinkRecord | None:
        """The link's books after the last tick (None before the first)."""
        if self._last is None:
            return None
        W, f1, xE_delayed = self._last
        mp, sp = self.master_site.passivity, self.slave_site.passivity
        return LinkRecord(W, mp.E_pc + sp.E_pc, mp.level, sp.level, f1, xE_delayed)

    def log_row(self) -> np.ndarray:
        """This tick's link columns (after :meth:`control`)."""
        r = self.record
        return np.concatenate(((r.W_link, r.E_pc, r.H_master, r.H_slave), r.f1_k, r.xE_delayed))

    def packet_stats(self) -> dict:
        """Packets sent, lost and late-dropped over both channels."""
        a, b = self.link.master_to_slave.stats(), self.link.slave_to_master.stats()
        return {"sent": a.sent + b.sent, "lost": a.lost + b.lost,
                "late_dropped": a.late_dropped + b.late_dropped}  # fmt: skip
