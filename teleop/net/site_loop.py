"""One site's control loop in wall-clock time over a UDP link (docs/network.md).

A :class:`SiteLoop` runs its own arm's plant at the physics rate and its site's control step
at the control rate, paced by a :class:`~teleop.net.pacing.RateLimiter`; before tick 0 it
waits for its peer (bounded by ``connect_timeout_s``); at every tick the
:class:`~teleop.net.watchdog.Watchdog` gives the link's state. Subclasses
(:class:`~teleop.net.master_loop.MasterLoop`, :class:`~teleop.net.slave_loop.SlaveLoop`)
supply the tick. Exit statuses: 0 done, 3 diverged, 4 peer lost (never came, or lost for
``peer_timeout_s``), 130 stopped by SIGINT/SIGTERM.
"""

from __future__ import annotations

import gc
import math
import time
from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np

from teleop.link.channel import Link
from teleop.link.packet import Packet
from teleop.net.pacing import RateLimiter
from teleop.net.udp_channel import UdpChannel, UdpEndpoint
from teleop.net.watchdog import Watchdog, WatchdogParams
from teleop.plants.plant import StepStart
from teleop.simulation.log_layout import LogLayout
from teleop.simulation.run_log import RunLog
from teleop.simulation.run_result import Divergence, RunResult
from teleop.simulation.scenario import Scenario

EXIT_DONE, EXIT_DIVERGED, EXIT_PEER_LOST, EXIT_INTERRUPTED = 0, 3, 4, 130
POLL_S = 1e-3  # wait between polls while connecting [s]


class SiteRun(NamedTuple):
    """A site's run: its log (None if the peer never came), summary block, exit status."""

    result: RunResult | None
    summary: dict
    status: int
    message: str | None


class SiteLoop(ABC):
    """The loop shared by both sites.

    Args:
        scenario: The run's scenario (this site uses its own arm, plant and site of it).
        endpoint: The site's UDP socket.
        link: Both channels (this site sends on one and receives on the other).
        watchdog: The watchdog's thresholds.
    """

    name = "site"

    def __init__(
        self,
        scenario: Scenario,
        endpoint: UdpEndpoint,
        link: Link,
        watchdog: WatchdogParams | None = None,
    ):
        sim = scenario.simulator
        self.scenario, self.endpoint, self.link = scenario, endpoint, link
        self.dt, self.h, self.substeps = sim.control_dt, sim.physics_dt, sim.substeps
        self.limiter = RateLimiter(self.dt)
        self.watchdog = Watchdog(watchdog)
        self.publisher = None  # a JointStatePublisher (``--ros2``), or None
        self.one_way_min_s = math.inf  # min over packets of (receive time - sender's stamp)
        self._rx_seq = -1
        self.hellos = 0  # hellos sent while connecting (counted in the packets sent too)

    @property
    @abstractmethod
    def incoming(self) -> UdpChannel:
        """The channel this site receives on."""

    @property
    @abstractmethod
    def outgoing(self) -> UdpChannel:
        """The channel this site sends on."""

    @abstractmethod
    def layout(self) -> LogLayout:
        """The site's log layout."""

    @abstractmethod
    def connect_step(self) -> None:
        """What the site does while it waits for its peer (before polling)."""

    @abstractmethod
    def tick(self, k: int, t: float, log: RunLog) -> str | None:
        """Tick k at time t [s]: sense, exchange, act, log, advance; a divergence cause."""

    def now(self) -> float:
        """Wall-clock time since tick 0 [s]."""
        return self.limiter.now()

    def receive(self):
        """The newest packet, the link's state and the watchdog's gain after it."""
        ch = self.incoming
        rx = ch.receive(time.perf_counter())
        now = self.now()
        last = None if ch.last_delivery is None else ch.last_delivery - self.limiter.t0
        state = self.watchdog.update(now, last)
        if rx is not None and rx.seq != self._rx_seq:
            self._rx_seq = rx.seq
            if rx.stamp >= 0:
                self.one_way_min_s = min(self.one_way_min_s, now - rx.stamp)
        return rx, state, self.watchdog.gain

    def link_scalars(self, rx: Packet | None, state: int, gain: float) -> tuple:
        """The link's log scalars: W_port, E_pc, tank level, rx seq and stamp, state, gain."""
        p = self.site.passivity
        seq, stamp = (-1, np.nan) if rx is None else (rx.seq, rx.stamp)
        return (self.W_port, p.E_pc, p.level, seq, stamp, state, gain)

    def advance(self, t: float, state, load, tau: np.ndarray, e_kin: float):
        """Advance the plant under tau [N m] over the control period from the tick's state.

        Sets q, v and adds the control work to W_ctrl [J]; returns (the divergence cause or
        None, the external load's work over the period [J]).
        """
        cause = finite_cause(tau, e_kin, self.scenario.simulator.energy_limit_J)
        start = StepStart(state, load) if self.plant.model is self.robot else None
        step = self.plant.advance(t, tau, self.h, self.substeps, start)
        self.q, self.v = step.q, step.v
        self.W_ctrl += step.W_control
        return cause, step.W_external

    def run(self, duration_s: float, stop, log_folder=None, on_start=None) -> SiteRun:
        """Wait for the peer, then run the ticks of ``duration_s`` [s] in wall-clock time.

        Args:
            duration_s: Run time [s].
            stop: Checked at every tick (a callable returning True to stop).
            log_folder: Where the log streams its rows (None: a temporary folder).
            on_start: Called once when the peer has answered, before tick 0.
        """
        log = RunLog(self.layout(), log_folder)
        gc.collect()
        gc.freeze()  # what exists now is never scanned again: shorter collections in the loop
        if not self._connect(stop):
            status, msg = self._unconnected(stop)
            return SiteRun(None, self.summary(status, msg), status, msg)
        ticks = int(round(duration_s / self.dt))
        status, message, diverged = EXIT_DONE, None, None
        wall = time.perf_counter()
        self.limiter.restart()
        if on_start is not None:
            on_start()
        for k in range(ticks + 1):
            cause = self.tick(k, k * self.dt, log)
            if self.publisher is not None and cause is None:
                self.publisher.tick(k, self.robot.angles(self.q), self.v, self.tau)
            status, message = self._ending(k * self.dt, cause, stop)
            if status != EXIT_DONE:
                diverged = None if cause is None else Divergence(k * self.dt, cause)
                break
            if k < ticks:
                self.limiter.sleep()
        log.flush()
        result = RunResult(log, diverged, time.perf_counter() - wall, status == EXIT_INTERRUPTED)
        return SiteRun(result, self.summary(status, message), status, message)

    def _ending(self, t: float, cause: str | None, stop) -> tuple[int, str | None]:
        """(exit status, message) if the loop ends after the tick at t [s], else (0, None)."""
        if cause is not None:
            return EXIT_DIVERGED, f"diverged at t = {t:.3f} s: {cause}"
        if self.watchdog.gone(self.now()):
            timeout = self.watchdog.params.peer_timeout_s
            return (
                EXIT_PEER_LOST,
                f"peer lost at t = {t:.3f} s: no packet for {timeout:g} s (peer timeout)",
            )
        if stop():
            return EXIT_INTERRUPTED, f"interrupted at t = {t:.3f} s"
        return EXIT_DONE, None

    def _unconnected(self, stop) -> tuple[int, str]:
        """(exit status, message) when tick 0 never came: a stop (130) or no peer (4)."""
        if stop():
            return EXIT_INTERRUPTED, "interrupted while waiting for the peer; nothing was run"
        timeout = self.watchdog.params.connect_timeout_s
        return (
            EXIT_PEER_LOST,
            f"the peer never answered within {timeout:g} s (connect timeout); nothing was run",
        )

    def _connect(self, stop) -> bool:
        """Poll until a packet of the peer arrives (or the connect timeout, or a stop)."""
        end = time.perf_counter() + self.watchdog.params.connect_timeout_s
        while time.perf_counter() < end and not stop():
            self.connect_step()
            if self.incoming.receive(time.perf_counter()) is not None:
                return True
            time.sleep(POLL_S)
        return False

    def summary(self, status: int, message: str | None) -> dict:
        """The site's block of its summary: loop timing, watchdog, packets, exit."""
        rx, tx = self.incoming, self.outgoing
        stats = rx.stats()
        return {
            "site": self.name,
            "port": self.endpoint.port,
            "peer": None if self.endpoint.peer is None else list(self.endpoint.peer),
            "loop": self.limiter.stats(),
            "watchdog": self.watchdog.summary(),
            "packets": {
                "sent": tx.stats().sent,
                "hellos": self.hellos,
                "received": rx.arrived,
                "delivered": stats.delivered,
                "lost": stats.lost + rx.wire_lost,
                "impairment_lost": stats.lost,
                "wire_lost": rx.wire_lost,
                "late_dropped": stats.late_dropped,
                "send_errors": self.endpoint.send_errors,
                "datagrams": self.endpoint.datagrams,  # read from the socket, valid or not
            },
            "rejected": rx.rejects()._asdict(),  # by reason: teleop.net.udp_channel
            "session": rx.session.summary(),  # authenticated, sessions taken, id (link.session)
            "one_way_min_s": None if math.isinf(self.one_way_min_s) else self.one_way_min_s,
            "exit": {"status": status, "message": message},
            "ros2": None
            if self.publisher is None
            else {"topic": self.publisher.topic, "published": self.publisher.published},
        }


def finite_cause(tau: np.ndarray, e_kin: float, limit_J: float) -> str | None:
    """Why a tick diverged (a non-finite torque, runaway kinetic energy), or None."""
    if not np.all(np.isfinite(tau)):
        return "non-finite control torque (singular Jacobian?)"
    if e_kin > limit_J:
        return f"runaway kinetic energy {e_kin:.3g} J > limit {limit_J:.3g} J"
    return None
