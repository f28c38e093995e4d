"""What the link's protection costs per packet, against the 1 ms control period.

``python -m teleop.link.link_cost [CONFIG] [N]`` times, for N packets of each direction of
CONFIG's pair (default: paper, 20000), with a key:

- send: pack and tag a packet (the session's ``seal``: encode, header, HMAC-SHA256);
- receive: what a UdpChannel does with a datagram before the channel model (the header, the
  session's screen: halves, address, tag, replay window; the value checks; the window's mark;
  decoding the message), without the socket.

and, for comparison, the layout alone as version 1 of the wire did (pack without a tag,
unpack and decode). It prints the median and p99 of each [us], and per site (one send and
one receive a tick) their sum as a share of the control period (docs/network.md, section 9
quotes the figures of this machine).
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from teleop.configs import PairConfig
from teleop.link.packet import Packet
from teleop.link.replay_window import ReplayWindow
from teleop.net.build import NetParams, _build, loopback_sessions
from teleop.net.udp_channel import UdpEndpoint
from teleop.simulation.scenario import Scenario
from teleop.sites.layouts import ForceMessage, StateMessage


def _times(call, items, clock=time.perf_counter_ns) -> np.ndarray:
    """Each call's duration [us] over ``items`` (``clock``: wall, or the thread's CPU time)."""
    out = np.empty(len(items))
    for i, item in enumerate(items):
        start = clock()
        call(item)
        out[i] = clock() - start
    return 1e-3 * out


def _messages(scenario: Scenario) -> tuple:
    """A state message at the master's start and a force message of the pair."""
    master = scenario.master
    s1 = master.update(scenario.q1_0, np.full(master.nv, 0.1))
    state = StateMessage(s1, np.zeros(master.nv), False, 0.0)
    return state, ForceMessage(np.full(master.task_dim, 0.5), 0.0)


def link_cost(config: str = "paper", n: int = 20000) -> dict:
    """{direction: {"send_us": (median, p99), "receive_us": (median, p99)}} for n packets."""
    endpoints = [UdpEndpoint(0, None, "127.0.0.1") for _ in range(2)]
    try:
        scenario = Scenario.from_config(PairConfig.load(config))
        net = NetParams(key=os.urandom(32))
        sessions = loopback_sessions(scenario, *endpoints, net)
        loops = [
            _build(role, Scenario.from_config(PairConfig.load(config)), e, net, s)
            for role, e, s in zip(("master", "slave"), endpoints, sessions, strict=True)
        ]
        state, force = _messages(scenario)
        out = {}
        for name, sender, receiver, message in (
            ("master->slave", loops[0], loops[1], state),
            ("slave->master", loops[1], loops[0], force),
        ):
            out[name] = _direction(sender.outgoing, receiver.incoming, message, n)
        return out
    finally:
        for e in endpoints:
            e.close()


def _direction(out, inc, message, n: int) -> dict:
    """Send and receive costs of one direction [us]: (median, p99) of each."""
    packets = [Packet(seq, 1e-3 * seq, message) for seq in range(n)]
    session, codec = out.session, out.layout
    wire = [session.seal(codec, p) for p in packets]
    send = _times(lambda p: session.seal(codec, p), packets)
    address = inc.session.current.address
    t0 = time.perf_counter()
    items = [(data, t0 + 1e-3 * i) for i, data in enumerate(wire)]
    receive = _times(lambda item: inc._admitted(item[0], address, item[1]), items)
    bare_send = _times(codec.pack, packets)  # no halves, no tag: the layout's own work
    bare_receive = _times(inc.layout.unpack, wire)
    # the same on the thread's CPU clock: a p99 without the time the scheduler took away
    inc.session.current.window = ReplayWindow(inc.session.rate_hz)
    cpu_send = _times(lambda p: session.seal(codec, p), packets, time.thread_time_ns)
    cpu_receive = _times(
        lambda item: inc._admitted(item[0], address, item[1]), items, time.thread_time_ns
    )
    refused = sum(inc.rejects())
    if refused:
        raise RuntimeError(f"{refused} of the timed packets were refused: {inc.rejects()}")
    return {
        "bytes": len(wire[0]),
        "send_us": _stats(send),
        "receive_us": _stats(receive),
        "cpu_send_us": _stats(cpu_send),
        "cpu_receive_us": _stats(cpu_receive),
        "layout_send_us": _stats(bare_send),
        "layout_receive_us": _stats(bare_receive),
    }


def _stats(times: np.ndarray) -> tuple[float, float]:
    """(median, p99) [us]."""
    return float(np.median(times)), float(np.percentile(times, 99))


def main(argv: list[str]) -> None:
    """Print the figures of ``link_cost``."""
    config = argv[0] if argv else "paper"
    n = int(argv[1]) if len(argv) > 1 else 20000
    figures = link_cost(config, n)
    for name, f in figures.items():
        (sm, sp), (rm, rp) = f["send_us"], f["receive_us"]
        print(
            f"{name} ({f['bytes']} bytes): send (pack + MAC) median {sm:.1f} us, p99 {sp:.1f} "
            f"us; receive (verify + checks + unpack) median {rm:.1f} us, p99 {rp:.1f} us; "
            f"the layout alone: {f['layout_send_us'][0]:.1f} and "
            f"{f['layout_receive_us'][0]:.1f} us median"
        )
    ms, sm = figures["master->slave"], figures["slave->master"]
    for site, sent, received in (("master", ms, sm), ("slave", sm, ms)):
        median = sent["send_us"][0] + received["receive_us"][0]
        p99 = sent["send_us"][1] + received["receive_us"][1]
        cpu = sent["cpu_send_us"][1] + received["cpu_receive_us"][1]
        bare = sent["layout_send_us"][0] + received["layout_receive_us"][0]
        print(
            f"{site} site, one send and one receive a tick: median {median:.1f} us "
            f"({median / 10:.1f} % of the 1 ms period; {median - bare:.1f} us more than the "
            f"layout alone), p99 {p99:.1f} us (on the thread's CPU clock: {cpu:.1f} us)"
        )


if __name__ == "__main__":
    main(sys.argv[1:])
