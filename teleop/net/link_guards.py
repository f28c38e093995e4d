"""A site's session and the checks of what it receives, from its scenario (docs/network.md).

:func:`link_guards` gives both UdpChannels of a site their shared session
(:mod:`teleop.link.session`: the handshake, the keys, the pinned peer, the replay window)
and the value checks of the packets each receives (:mod:`teleop.link.packet_checks`).
"""

from __future__ import annotations

import socket
from typing import NamedTuple

from teleop.link.auth import LinkKeys
from teleop.link.packet import PacketLayout
from teleop.link.packet_checks import ForceChecks, StateChecks, energy_bound
from teleop.link.session import LinkSession, MasterSession, SlaveSession
from teleop.passivity.energy_tank import TankParams
from teleop.simulation.scenario import Scenario


class Guards(NamedTuple):
    """What a site's channels check: the session, and each direction's value checks."""

    session: LinkSession
    state_checks: StateChecks
    force_checks: ForceChecks


def link_guards(role: str, scenario: Scenario, states: PacketLayout, forces: PacketLayout,
                net, peer=None, session: LinkSession | None = None) -> Guards:  # fmt: skip
    """The session (a new one, or ``session``) and the checks of a site of ``scenario``.

    Args:
        role: ``"master"`` or ``"slave"``.
        scenario: The run's scenario (the master arm's model bounds both directions' values).
        states: The state packets' layout.
        forces: The force packets' layout (a slave answers a hello with one of zeros).
        net: The site's :class:`~teleop.net.build.NetParams` (key, passivity, watchdog).
        peer: The slave's ``--peer`` (host, port): the only address a hello may come from.
        session: A session already agreed (in-process loops), or None: a new one.
    """
    sim = scenario.simulator
    rate_hz = 1.0 / sim.control_dt  # a site sends one packet a tick at most
    if session is None:
        keys, quiet_s = LinkKeys(net.key), net.watchdog.watchdog_s
        if role == "master":
            session = MasterSession(keys, rate_hz, quiet_s)
        else:
            session = SlaveSession(keys, rate_hz, quiet_s, forces, _resolved(peer))
    table = scenario.config.model.link
    tank_max = TankParams().max_J if table is None else table.tank.max_J
    energy_max = energy_bound(net.passivity, tank_max)
    master = scenario.master
    return Guards(
        session,
        StateChecks(states, master, energy_max, sim.energy_limit_J),
        ForceChecks(master, energy_max),
    )


def _resolved(peer):
    """(IP address, port) of a (host, port) as a datagram's sender shows it, or None."""
    if peer is None:
        return None
    try:
        return socket.gethostbyname(peer[0]), peer[1]
    except OSError:  # not resolvable here: only that literal name would match (never)
        return peer
