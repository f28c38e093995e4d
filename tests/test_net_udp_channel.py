"""UdpChannel: the link's Channel over a loopback socket (docs/network.md).

Every channel belongs to a session (the wire layout of version 2 carries its halves and a
tag): here the sender is a slave site's end and the receiver a master site's, in a session
agreed beforehand (``agreed_pair``), so that the tests below see the transport alone. The
session's own refusals are tested in ``tests/test_link_session.py``.
"""

import socket
import struct
import time

import numpy as np
import pytest

from teleop.link.auth import LinkKeys
from teleop.link.packet import HEADER, MAGIC, PacketLayout
from teleop.link.session import agreed_pair
from teleop.link.simulated_channel import ChannelParams
from teleop.net.udp_channel import UdpChannel, UdpEndpoint

LAYOUT = PacketLayout(2, (("f1", 2), ("energy", 1)))


class Pair:
    """A sender (a slave site's end) and a receiver (a master site's) in one session."""

    def __init__(self):
        self.rx = UdpEndpoint(0, None, "127.0.0.1")
        self.tx = UdpEndpoint(0, ("127.0.0.1", self.rx.port), "127.0.0.1")
        self.rx.peer = ("127.0.0.1", self.tx.port)
        where = [("127.0.0.1", e.port) for e in (self.rx, self.tx)]
        self.rx_session, self.tx_session = agreed_pair(LinkKeys(), 1000.0, 0.05, LAYOUT, *where)

    def channel(self, endpoint, *args, **kw) -> UdpChannel:
        """A channel of LAYOUT on ``endpoint`` in its side's session."""
        session = self.rx_session if endpoint is self.rx else self.tx_session
        return UdpChannel(endpoint, LAYOUT, *args, session=session, **kw)

    def wire(self, seq, stamp=0.0) -> bytes:
        """The bytes the sender's session sends for packet ``seq``."""
        return self.tx_session.seal(LAYOUT, _packet(seq, stamp))


@pytest.fixture
def pair():
    """A receiving endpoint on a free loopback port and a sender aimed at it."""
    link = Pair()
    try:
        yield link
    finally:
        link.tx.close()
        link.rx.close()


def _packet(seq, stamp=0.0):
    return LAYOUT.compose(seq, stamp, f1=[seq, -seq], energy=0.5)


def _receive_until(channel, count, timeout_s=2.0):
    """Receive until ``count`` datagrams arrived (bounded in time)."""
    end = time.perf_counter() + timeout_s
    newest = None
    while time.perf_counter() < end:
        newest = channel.receive(time.perf_counter())
        if channel.arrived + sum(channel.rejects()) >= count:
            break
        time.sleep(1e-3)
    return newest


def test_packets_cross_the_socket_bit_for_bit_and_the_newest_is_kept(pair):
    out, inc = pair.channel(pair.tx), pair.channel(pair.rx)
    for seq in range(5):
        out.send(0.001 * seq, _packet(seq, 0.001 * seq))
    newest = _receive_until(inc, 5)
    assert newest.seq == 4 and newest.stamp == 0.004
    assert np.array_equal(newest.payload, _packet(4).payload)
    assert inc.stats().delivered >= 1 and inc.wire_lost == 0 and out.stats().sent == 5


def test_stale_packets_are_dropped_by_sequence_number_and_duplicates_refused(pair):
    inc = pair.channel(pair.rx)
    for seq in (3, 1, 3, 2, 5):
        pair.tx.send(pair.wire(seq))
    _receive_until(inc, 5)
    assert inc.receive(time.perf_counter()).seq == 5
    stats = inc.stats()
    assert stats.late_dropped == 2  # 1 and 2 (they arrived after 3)
    assert inc.rejects().replay == 1  # the second 3: refused by the session's window
    assert inc.wire_lost == 1  # seq 4 never came


def test_wrong_version_truncated_and_random_bytes_are_counted_and_ignored(pair):
    tx = pair.tx
    inc = pair.channel(pair.rx)
    good = pair.wire(7)
    wrong_version = good[:4] + bytes([99]) + good[5:]
    rng = np.random.default_rng(0)
    junk = [rng.bytes(n) for n in (1, 23, 40, 200)]
    for data in (wrong_version, good[:10], good[:-8], *junk, good + b"x", good):
        tx.send(data)
    newest = _receive_until(inc, 9)
    assert newest is not None and newest.seq == 7
    r = inc.rejects()
    assert r.wrong_version == 1
    assert r.truncated == 4  # 10 bytes, 8 short, and random strings of 1 and 23 bytes
    assert r.garbage == 3  # random strings of 40 and 200 bytes (no magic), 1 byte too long
    assert inc.arrived == 1


def test_a_header_with_the_right_magic_and_a_foreign_kind_is_garbage(pair):
    inc = pair.channel(pair.rx)
    pair.tx.send(HEADER.pack(MAGIC, 2, 9, 3, 0, 0, 0, 0.0) + struct.pack("<3d", 1, 2, 3))
    _receive_until(inc, 1)
    assert inc.rejects().garbage == 1 and inc.receive(time.perf_counter()) is None


def test_the_channel_model_delays_and_loses_on_the_receive_side(pair):
    tx = pair.tx
    params = ChannelParams(delay_s=0.03, loss=0.3)
    inc = pair.channel(pair.rx, params, np.random.default_rng(3))
    n = 400
    t0 = time.perf_counter()
    first = None
    for seq in range(n):  # 1 packet per ms, as a site sends
        tx.send(pair.wire(seq))
        if inc.receive(time.perf_counter()) is not None and first is None:
            first = time.perf_counter() - t0
        time.sleep(1e-3)
    while time.perf_counter() - t0 < n * 1e-3 + 1.0 and inc.arrived < n:
        inc.receive(time.perf_counter())
        time.sleep(1e-3)
    assert first is not None and first >= 0.03 - 1e-3  # nothing before the delay
    stats = inc.stats()
    assert inc.arrived == n and inc.wire_lost == 0
    # loss 0.3 of 400 packets: mean 120, std 9.2
    assert abs(stats.lost - 0.3 * n) < 5 * np.sqrt(n * 0.3 * 0.7)


def test_the_receiver_takes_only_its_peers_packets(pair):
    inc = pair.channel(pair.rx)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as other:
        other.bind(("127.0.0.1", 0))
        other.sendto(pair.wire(0), ("127.0.0.1", pair.rx.port))  # the right bytes, elsewhere
        _receive_until(inc, 1)
    assert inc.rejects().stranger == 1 and inc.receive(time.perf_counter()) is None
    pair.tx.send(pair.wire(0))
    _receive_until(inc, 2)
    assert inc.receive(time.perf_counter()).seq == 0


def test_sending_without_a_peer_or_to_a_closed_port_raises_nothing():
    lone = UdpEndpoint(0, None, "127.0.0.1")
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    closed = probe.getsockname()[1]
    probe.close()
    try:
        assert lone.send(b"x") is False
        lone.peer = ("127.0.0.1", closed)
        for _ in range(3):
            lone.send(LAYOUT.pack(_packet(0)))  # (any bytes)
            lone.drain()
    finally:
        lone.close()


@pytest.mark.parametrize("port", [70000, 65536, -1])
def test_a_port_outside_0_to_65535_is_refused_before_binding(port):
    from teleop.errors import ConfigError

    with pytest.raises(ConfigError, match=rf"--listen {port}: .*0-65535"):
        UdpEndpoint(port, None, "127.0.0.1")


def test_port_0_still_binds_any_free_port():
    probe = UdpEndpoint(0, None, "127.0.0.1")
    try:
        assert 0 < probe.port <= 65535
    finally:
        probe.close()
