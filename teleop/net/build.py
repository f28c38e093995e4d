"""A site's loop from a scenario and the network options (docs/network.md)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from teleop.link.auth import LinkKeys
from teleop.link.channel import Link
from teleop.link.session import LinkSession, agreed_pair
from teleop.link.simulated_channel import ChannelParams
from teleop.net.link_guards import Guards, link_guards
from teleop.net.master_loop import MasterLoop
from teleop.net.site_loop import SiteLoop
from teleop.net.slave_loop import SlaveLoop
from teleop.net.udp_channel import UdpChannel, UdpEndpoint
from teleop.net.watchdog import WatchdogParams
from teleop.simulation.run_log import RunLog
from teleop.simulation.scenario import Scenario
from teleop.sites.build import build_split
from teleop.sites.layouts import force_codec, state_codec
from teleop.sites.link_from_config import tank_params, tdpa_params
from teleop.sites.split_controller import SplitController

ROLES = ("master", "slave")


@dataclass(frozen=True)
class NetParams:
    """What the link does besides the sockets.

    Attributes:
        master_to_slave: Impairment the slave site applies to what it receives.
        slave_to_master: Impairment the master site applies to what it receives.
        seed: Seed of the impairments' generators.
        passivity: ``"none"``, ``"tdpa"`` or ``"tank"``.
        watchdog: The watchdog's thresholds.
        rate_hz: Packets per second each site sends [Hz], or None: one at every control
            tick (a rate below the control rate sends at the ticks where a new packet
            period has begun, and the receiver holds the newest).
        key: The link's secret (``--key-file``), or None: an unauthenticated link.
    """

    master_to_slave: ChannelParams = ChannelParams()
    slave_to_master: ChannelParams = ChannelParams()
    seed: int = 0
    passivity: str = "none"
    watchdog: WatchdogParams = field(default_factory=WatchdogParams)
    rate_hz: float | None = None
    key: bytes | None = field(default=None, repr=False)  # never printed nor in a summary

    def block(self) -> dict:
        """The summary's description of the impairments and the passivity layer."""
        a, b = self.master_to_slave, self.slave_to_master
        return {
            "delay_ms": [1e3 * a.delay_s, 1e3 * b.delay_s],
            "jitter_ms": [1e3 * a.jitter_s, 1e3 * b.jitter_s],
            "jitter": a.jitter,
            "loss": [a.loss, b.loss],
            "burst_loss": None
            if a.burst_enter == 0
            else {"enter": a.burst_enter, "leave": a.burst_leave},
            "rate_hz": self.rate_hz,
            "seed": self.seed,
            "passivity": self.passivity,
        }


def warm_up(config, net: NetParams, ticks: int = 10) -> None:
    """Run a few ticks of both sites' loops on throwaway copies over a loopback pair.

    The first calls of the compiled kernels load them (tens of ms each); a loop paced to
    wall-clock time would start late by that much. The copies are built from the config
    (the site's own objects are untouched) and ticked back to back, without pacing.
    """
    a, b = UdpEndpoint(0, None, "127.0.0.1"), UdpEndpoint(0, None, "127.0.0.1")
    try:
        a.peer, b.peer = ("127.0.0.1", b.port), ("127.0.0.1", a.port)
        quiet = NetParams(passivity=net.passivity, watchdog=net.watchdog, key=net.key)
        sessions = loopback_sessions(Scenario.from_config(config), a, b, quiet)
        loops = [
            _build(role, Scenario.from_config(config), e, quiet, session)
            for role, e, session in zip(ROLES, (a, b), sessions, strict=True)
        ]
        logs = [RunLog(loop.layout()) for loop in loops]
        for k in range(ticks):
            for loop, log in zip(loops, logs, strict=True):
                loop.tick(k, k * loop.dt, log)
    finally:
        a.close()
        b.close()


def _observer(scenario: Scenario):
    """The human-torque observer: the controller's, or the master site's of a split scenario."""
    loop = scenario.simulator.controller
    if isinstance(loop, SplitController):  # the config has a [link] table
        return loop.master_site.observer
    return scenario.controller.observer


def loopback_sessions(scenario: Scenario, master: UdpEndpoint, slave: UdpEndpoint,
                      net: NetParams) -> tuple[LinkSession, LinkSession]:  # fmt: skip
    """A master's and a slave's session already agreed, for two loops of one process."""
    rate_hz = 1.0 / scenario.simulator.control_dt
    forces = force_codec(scenario.master.task_dim).layout
    where = [("127.0.0.1", e.port) for e in (master, slave)]
    return agreed_pair(LinkKeys(net.key), rate_hz, net.watchdog.watchdog_s, forces, *where)


def site_loop(role: str, scenario: Scenario, endpoint: UdpEndpoint, net: NetParams,
              session: LinkSession | None = None) -> SiteLoop:  # fmt: skip
    """The loop of the master or the slave site of ``scenario`` over ``endpoint``, warmed up.

    The observer moves from the controller to the master site (as in the simulated split);
    each site applies the channel model to what it receives. ``session``: one already
    agreed (:func:`loopback_sessions`), or None: the site's own, agreed in the handshake.
    """
    warm_up(scenario.config, net)
    return _build(role, scenario, endpoint, net, session)


def _udp_link(role: str, endpoint: UdpEndpoint, states, forces, net: NetParams,
              guards: Guards) -> Link:  # fmt: skip
    """Both channels over the site's endpoint: the impairment on the receiving one only."""
    rng_ms, rng_sm = (np.random.default_rng(s) for s in np.random.SeedSequence(net.seed).spawn(2))
    sending = ChannelParams(rate_hz=net.rate_hz)  # the sender's end: its packet rate only
    slave_rx = role == "slave"
    ms = net.master_to_slave if slave_rx else sending
    sm = sending if slave_rx else net.slave_to_master
    return Link(
        UdpChannel(
            endpoint, states, ms, rng_ms, session=guards.session, checks=guards.state_checks
        ),
        UdpChannel(
            endpoint, forces, sm, rng_sm, session=guards.session, checks=guards.force_checks
        ),
    )


def _build(role: str, scenario: Scenario, endpoint: UdpEndpoint, net: NetParams,
           session: LinkSession | None = None) -> SiteLoop:  # fmt: skip
    controller = scenario.controller
    observer = _observer(scenario)
    controller.observer = None
    master = scenario.master
    states = state_codec(master.update(scenario.q1_0, np.zeros(master.nv)))
    forces = force_codec(master.task_dim)
    # the session and the checks of what each channel receives (teleop.net.link_guards)
    peer = endpoint.peer if role == "slave" else None
    guards = link_guards(role, scenario, states.layout, forces.layout, net, peer, session)
    link = _udp_link(role, endpoint, states, forces, net, guards)
    saturate = scenario.config.model.saturate_torques
    table = scenario.config.model.link  # its [link.tdpa] and [link.tank] parameters
    tdpa, tank = (None, None) if table is None else (tdpa_params(table), tank_params(table))
    split = build_split(controller, observer, link, net.passivity, tdpa, tank, saturate)
    if role == "master":
        return MasterLoop(scenario, split.master_site, endpoint, link, net.watchdog)
    return SlaveLoop(scenario, split.slave_site, endpoint, link, net.watchdog)
