"""`SlaveLoop`: the robot's site in wall-clock time, where the decomposition runs.

It waits for the master's first packet (a hello or a state packet), then runs. While the
watchdog reports the link ``lost`` the slave site is given the newest state packet with its
clutch flag set: the controller holds the slave where it is with its task PD (the clutch
hold) and sends f1 = 0; when packets come back the clutch releases and the controller
re-latches the mapping, so the slave does not jump to where the master went meanwhile
(docs/network.md). On a MuJoCo plant with loose objects each row ends with their poses at the
tick, as in ``teleop run`` (``pose_<name>``, docs/mujoco.md).
"""

from __future__ import annotations

import numpy as np

from teleop.link.packet import Packet
from teleop.net.site_log import slave_layout
from teleop.net.site_loop import SiteLoop
from teleop.net.watchdog import LOST, WatchdogParams
from teleop.simulation.log_layout import LogLayout
from teleop.simulation.run_log import RunLog
from teleop.sites.slave_site import SlaveSite


class SlaveLoop(SiteLoop):
    """The slave site's loop (arguments as :class:`SiteLoop`, plus the slave site)."""

    name = "slave"

    def __init__(
        self, scenario, site: SlaveSite, endpoint, link, watchdog: WatchdogParams | None = None
    ):
        super().__init__(scenario, endpoint, link, watchdog)
        self.site, self.robot = site, site.controller.slave
        sim = scenario.simulator
        self.plant = sim.slave_plant
        #: Names of the plant's loose objects (a MuJoCo plant's; none on a Pinocchio plant).
        self.objects = tuple(getattr(self.plant, "loose_objects", ()))
        self.q, self.v = scenario.q2_0.copy(), np.zeros(self.robot.nv)
        self.plant.reset(self.q, self.v)
        master = site.controller.master
        site.start(scenario.q1_0, np.zeros(master.nv), self.q, self.v)
        self.k = len(master.task.position_rows)
        self._x1_start = master.update(scenario.q1_0, np.zeros(master.nv)).x[: self.k]
        self.W_ctrl = self.W_env = self.W_port = 0.0
        self.tau = np.zeros(self.robot.nv)  # the torque applied at the last tick [N m]
        self._seq = 0  # the next force packet's sequence number (one per packet sent)

    @property
    def incoming(self):
        """Master -> slave."""
        return self.link.master_to_slave

    @property
    def outgoing(self):
        """Slave -> master."""
        return self.link.slave_to_master

    def layout(self) -> LogLayout:
        """The slave site's columns."""
        r = self.robot
        return slave_layout(r.nv, r.task_dim, self.k, self.objects)

    def connect_step(self) -> None:
        """Nothing to send before the master is heard from."""

    def tick(self, k: int, t: float, log: RunLog) -> str | None:
        """Receive, control (hold while lost), send f1, log, advance the plant."""
        s2 = self.robot.update(self.q, self.v)
        load = self.plant.load(t, s2)
        rx, state, gain = self.receive()
        packet = self._held(rx) if state == LOST else rx
        step = self.site.control(packet, s2, load.tau, self.dt)
        out = self.outgoing
        if out.send(t, self.site.packet(t, self._seq, step.f1, out.ready(t))):
            self._seq += 1
        self.W_port += step.power * self.dt
        o = step.out
        self.tau = o.tau2
        e = self.plant.energy(s2)
        x1 = self._x1_start if packet is None else packet.payload.state.x[: self.k]
        f_e = np.zeros(self.k) if load.f is None else load.f
        link = self.link_scalars(rx, state, gain)
        scalars = np.array(
            (
                o.clutched,
                o.saturated,
                o.damped,
                e.kinetic,
                e.potential,
                self.W_ctrl,
                self.W_env,
                *link,
            ),
            dtype=float,
        )
        log.append(
            np.array((t, self.now())),
            self.robot.angles(self.q),
            self.v,
            s2.task_coordinates,
            o.tau2,
            load.tau,
            f_e,
            o.xE,
            x1,
            scalars,
            *((self.plant.object_poses(),) if self.objects else ()),
        )
        cause, work = self.advance(t, s2, load, o.tau2, e.kinetic)
        self.W_env += work
        return cause

    def _held(self, rx: Packet | None) -> Packet | None:
        """The newest state packet with its clutch flag set (the slave holds)."""
        return None if rx is None else rx._replace(payload=rx.payload._replace(clutch=True))
