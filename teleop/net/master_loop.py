"""`MasterLoop`: the haptic device's site in wall-clock time (docs/network.md).

The scripted operator acts on the master's plant here. While it waits for the slave site the
master sends a *hello* every 10 ms: its start state with the stamp -1 (a negative stamp is
not a clock reading). Each tick it senses and sends its state packet, takes the newest
force packet, scales the received force by the watchdog's gain (1 while the link is up,
fading to 0 over ``fade_s`` once it is lost) and applies the master site's torque.
"""

from __future__ import annotations

import time

import numpy as np

from teleop.link.packet import Packet
from teleop.net.site_log import master_layout
from teleop.net.site_loop import SiteLoop
from teleop.net.watchdog import WatchdogParams
from teleop.simulation.log_layout import LogLayout
from teleop.simulation.run_log import RunLog
from teleop.sites.layouts import StateMessage
from teleop.sites.master_site import MasterSite

HELLO_S = 0.01  # hello period while connecting [s]
HELLO_STAMP = -1.0


class MasterLoop(SiteLoop):
    """The master site's loop (arguments as :class:`SiteLoop`, plus the master site)."""

    name = "master"

    def __init__(
        self, scenario, site: MasterSite, endpoint, link, watchdog: WatchdogParams | None = None
    ):
        super().__init__(scenario, endpoint, link, watchdog)
        self.site, self.robot = site, site.robot
        sim = scenario.simulator
        self.plant, self.operator = sim.master_plant, sim.operator
        self.true_torque = sim.use_true_human_torque
        self.q, self.v = scenario.q1_0.copy(), np.zeros(self.robot.nv)
        self.plant.reset(self.q, self.v)
        s1 = self.robot.update(self.q, self.v)
        site.start(s1)
        if self.operator is not None:
            self.operator.start(s1.R)
        self._start, self._seq, self._next_hello = s1, 0, 0.0
        self.W_ctrl = self.W_human = self.W_port = 0.0
        self.tau = np.zeros(self.robot.nv)  # the torque applied at the last tick [N m]

    @property
    def incoming(self):
        """Slave -> master."""
        return self.link.slave_to_master

    @property
    def outgoing(self):
        """Master -> slave."""
        return self.link.master_to_slave

    def layout(self) -> LogLayout:
        """The master site's columns."""
        r = self.robot
        return master_layout(r.nv, r.task_dim, len(r.task.position_rows))

    def connect_step(self) -> None:
        """Send a hello (the start state, stamp -1) every HELLO_S."""
        if time.perf_counter() < self._next_hello:
            return
        self._next_hello = time.perf_counter() + HELLO_S
        zeros = np.zeros(self.robot.nv)
        hello = Packet(self._seq, HELLO_STAMP, StateMessage(self._start, zeros, False, 0.0))
        if self.outgoing.send(0.0, hello, paced=False):  # a packet rate paces the run only
            self._seq += 1
            self.hellos += 1

    def tick(self, k: int, t: float, log: RunLog) -> str | None:
        """Sense and send, receive, apply J1^T f1 (+ g1), log, advance the plant."""
        s1 = self.robot.update(self.q, self.v)
        load = self.plant.load(t, s1)
        clutch = self.operator.clutch_pressed(t) if self.operator is not None else False
        out = self.outgoing
        packet = self.site.sense(
            t, self._seq, s1, self.dt, load.tau if self.true_torque else None, clutch, out.ready(t)
        )
        if out.send(t, packet):  # one sequence number per packet sent (a packet rate skips)
            self._seq += 1
        rx, state, gain = self.receive()
        act = self.site.act(s1, self._faded(rx, gain), self.dt)
        self.tau = act.tau1
        self.W_port -= float(act.f1 @ s1.xdot) * self.dt
        e = self.plant.energy(s1)
        tau_h_hat = packet.payload.tau_h
        link = self.link_scalars(rx, state, gain)
        scalars = np.array(
            (float(clutch), act.saturated, e.kinetic, e.potential, self.W_ctrl, self.W_human, *link)
        )
        log.append(
            np.array((t, self.now())),
            self.robot.angles(self.q),
            self.v,
            s1.task_coordinates,
            act.tau1,
            load.tau,
            tau_h_hat,
            act.f1_rx,
            act.f1,
            scalars,
        )
        cause, work = self.advance(t, s1, load, act.tau1, e.kinetic)
        self.W_human += work
        return cause

    def _faded(self, rx: Packet | None, gain: float) -> Packet | None:
        """The force packet with f1 scaled by the watchdog's gain (the same packet at 1)."""
        if rx is None or gain == 1.0:
            return rx
        return rx._replace(payload=rx.payload._replace(f1=gain * rx.payload.f1))
