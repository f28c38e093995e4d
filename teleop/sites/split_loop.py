"""`SplitLoop`: what a split loop shares, wherever its controller runs (docs/delay.md).

Two sites joined by a link, run tick by tick in one process behind the controller's interface
(``start``, ``control``, ``set_clutch``), each site at its own control rate (a whole divisor
of the run's: a site whose period is several ticks acts at its ticks and holds its torque in
between, zero-order hold), and the link's books: the tick count, the net energy
W_link the two sites have put into the link, the passivity layers' dissipation and tank
levels, the packet counters and the log's link columns.

One tick is the same wherever the controller runs (docs/delay.md, sections 1 and 7): the
other site (the impedance side of the link's port: it receives a task force and sends its
state) senses and sends its state packet; the controller's site (the admittance side) runs
the controller on the newest state packet and sends the task force; the other site applies
the newest force packet with its own current state. A subclass says which site runs the
controller (``controller_at``), what each site is asked (``_sense``, ``_decide``), what its
record holds besides the scalars (``Record``) and how the output is joined (``_output``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.control.teleop_controller import ControlOutput
from teleop.link.channel import Link
from teleop.link.packet import Packet
from teleop.robot.robot_state import RobotState


class SplitLoop:
    """Two sites and a link (see the module).

    Args:
        master_site: The master's site (``robot``: the master arm; ``passivity``: its layer).
        slave_site: The slave's site (``passivity``: its layer).
        link: The two one-way channels.
        every: (master, slave) control period of each site [ticks of the run], >= 1.

    Attributes:
        Record: The record type: ``(W_link, E_pc, H_master, H_slave, *vectors)``.
        controller_at: The site that runs the controller: 0 the master's, 1 the slave's.
        sites: (master site, slave site), indexed like :attr:`link` and :attr:`every`.
        master_state: The master's state of the last tick (or of the start).
    """

    Record: type[NamedTuple]
    controller_at: int

    def __init__(self, master_site, slave_site, link: Link, every: tuple[int, int] = (1, 1)):
        self.master_site, self.slave_site = master_site, slave_site
        self.sites = (master_site, slave_site)
        self.link = link
        self.every = every  # (master, slave): each site's control period [ticks]
        self.master_state = None
        self._last: tuple | None = None
        self._held: tuple | None = None  # (controller site's step, other site's action)
        self._clutch = False
        self._k = 0
        self._W = 0.0

    @property
    def link(self) -> Link:
        """The two one-way channels (a new link takes their place in the tick)."""
        return self._link

    @link.setter
    def link(self, link: Link) -> None:
        for channel in getattr(self, "_link", ()):  # the link it replaces is listened to no more
            channel.passed_over = None
        self._link = link
        for i, site in enumerate(self.sites):  # site i receives on link[1 - i]: a tank credits
            site.passivity.listen(link[1 - i])  # the late packets' energy too
        c, o = self.controller_at, 1 - self.controller_at
        # (controller's site, other site) as indices, the channels into and out of the
        # controller's site, and the two sites
        self._route = (c, o, link[o], link[c], self.sites[c], self.sites[o])

    @property
    def controller(self):
        """The decomposed controller (at the site that runs it)."""
        return self.sites[self.controller_at].controller

    @property
    def null_space(self):
        """The controller's null-space controller (or None)."""
        return self.controller.null_space

    def energy_columns(self) -> tuple[tuple[str, str], ...]:
        """The controller's energy columns (its works by term, as its site sees them)."""
        return self.controller.energy_columns()

    def control(self, s1: RobotState, s2: RobotState, tau_e, dt: float,
                tau_h_true=None) -> ControlOutput:  # fmt: skip
        """One tick of both sites through the link (arguments as the controller's).

        The tick of the module, each site at its own ticks; a site between its ticks holds
        its last step (its torque, zero-order hold) and sends nothing. W_link books the
        controller site's port power over its period, less the other port's over its own.
        """
        t, k = self._next_tick(dt)
        self.master_state = s1
        c, o, into, out_of, site_c, site_o = self._route
        every, energy = self.every, 0.0
        due_o = k % every[o] == 0
        if due_o:
            into.send(t, self._sense(t, k, s1, s2, tau_e, every[o] * dt, tau_h_true, into.ready(t)))
        if k % every[c] == 0:
            dt_c = every[c] * dt  # [s]
            step, f, power = self._decide(into.receive(t), s1, s2, tau_e, dt_c, tau_h_true)
            out_of.send(t, site_c.packet(t, k, f, out_of.ready(t)))
            energy += power * dt_c
        else:
            step = self._held[0]
        if due_o:
            dt_o = every[o] * dt  # [s]
            act = site_o.act(s2 if o else s1, out_of.receive(t), dt_o)
            energy -= act.power * dt_o
        else:
            act = self._held[1]
        self._held = (step, act)
        return self._output(step, act, energy, s1, s2)

    def _sense(self, t: float, k: int, s1: RobotState, s2: RobotState, tau_e, dt: float,
               tau_h_true, ready: bool) -> Packet:  # fmt: skip
        """The other site's state packet of tick k at t [s] (``dt``: its period [s])."""
        raise NotImplementedError

    def _decide(self, packet: Packet | None, s1: RobotState, s2: RobotState, tau_e, dt: float,
                tau_h_true) -> tuple:  # fmt: skip
        """The controller site's step on the newest state packet (``dt``: its period [s]).

        Returns:
            (the step, the task force to send [N], the power its port puts into the link [W]:
            the force held over the last sample times the velocity the controller used).
        """
        raise NotImplementedError

    def _output(self, step, act, energy_J: float, s1: RobotState, s2: RobotState) -> ControlOutput:
        """Book the tick and join the controller's output with what the other site applied.

        Args:
            step: The controller site's step (this tick's or the one it holds).
            act: The other site's action (this tick's or the one it holds).
            energy_J: What both ports put into the link this tick [J].
            s1: The master's state.
            s2: The slave's state.
        """
        raise NotImplementedError

    def set_clutch(self, pressed: bool) -> None:
        """Press or release the clutch (it acts where the controller runs)."""
        self._clutch = bool(pressed)

    def _restart(self) -> None:
        """The books of a new run: clutch released, tick 0, W_link 0, the channels empty."""
        self._clutch, self._k, self._W, self._last, self._held = False, 0, 0.0, None, None
        for channel in self.link:
            channel.reset()

    def _next_tick(self, dt: float) -> tuple[float, int]:
        """(t [s], k) of this tick; the count moves on."""
        k = self._k
        self._k = k + 1
        return k * dt, k

    def _book(self, energy_J: float, *vectors: np.ndarray) -> None:
        """W_link += the energy both ports put into the link this tick [J].

        The controller's port: its force held over its last sample times the velocity it
        used, over its period; the other arm's port: minus its force times its velocity, over
        its period (each booked at its own ticks). ``vectors``: this tick's vector columns of
        the record, in its order.
        """
        self._W += energy_J
        self._last = (self._W, *vectors)

    @property
    def record(self):
        """The link's books after the last tick (None before the first)."""
        if self._last is None:
            return None
        W, *vectors = self._last
        mp, sp = self.master_site.passivity, self.slave_site.passivity
        return self.Record(W, mp.E_pc + sp.E_pc, mp.level, sp.level, *vectors)

    def log_groups(self) -> tuple[tuple[str, int, str, bool], ...]:
        """The log columns a split run adds: (name, size, unit, scalar) in :meth:`log_row` order.

        The four scalars, then one group per vector field of :attr:`Record`: forces
        (``f*``) in N (N, N m for a pose), the rest in the task's units.
        """
        robot = self.master_site.robot
        m = robot.task_dim
        pose = m > len(robot.task.position_rows)
        units = {"f": "N, N m" if pose else "N", "x": "m, rad" if pose else "m"}
        scalars = [(name, 1, "J", True) for name in ("W_link", "E_pc", "H_master", "H_slave")]
        vectors = [(name, m, units[name[0]], False) for name in self.Record._fields[4:]]
        return (*scalars, *vectors)

    def log_row(self) -> np.ndarray:
        """This tick's link columns (after ``control``)."""
        r = self.record
        return np.concatenate((np.array(r[:4], float), *r[4:]))

    def packet_stats(self) -> dict:
        """Packets sent, lost and late-dropped over both channels."""
        a, b = self.link.master_to_slave.stats(), self.link.slave_to_master.stats()
        return {"sent": a.sent + b.sent, "lost": a.lost + b.lost,
                "late_dropped": a.late_dropped + b.late_dropped}  # fmt: skip
