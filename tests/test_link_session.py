"""Sessions of the UDP link over loopback sockets (teleop.link.session, docs/network.md §9).

A master's and a slave's end, each a session shared by its two UdpChannels as the sites
build them, exchange real datagrams on 127.0.0.1: the handshake, the refusals by reason,
the restarted master, and the watchdog's clock (the channel's ``last_delivery``) that no
refused datagram moves.
"""

import socket
import time

import numpy as np
import pytest

from teleop.link.auth import LinkKeys
from teleop.link.packet import HEADER, Packet, PacketLayout
from teleop.link.session import MasterSession, SlaveSession
from teleop.net.udp_channel import UdpChannel, UdpEndpoint

STATE = PacketLayout(1, (("x", 2), ("clutch", 1)))
FORCE = PacketLayout(2, (("f1", 2), ("energy", 1)))
QUIET_S = 0.05
SECRET = bytes(range(100, 132))


def _state(seq: int, stamp: float) -> Packet:
    return STATE.compose(seq, stamp, x=[0.1, seq], clutch=0.0)


class Master:
    """A master's end: its endpoint aimed at the slave, its session and channels."""

    def __init__(self, slave_port: int, secret=SECRET):
        self.endpoint = UdpEndpoint(0, ("127.0.0.1", slave_port), "127.0.0.1")
        self.session = MasterSession(LinkKeys(secret), 1000.0, QUIET_S)
        self.out = UdpChannel(self.endpoint, STATE, session=self.session)
        self.inc = UdpChannel(self.endpoint, FORCE, session=self.session)
        self.seq = 0

    def send(self, stamp: float) -> None:
        """A hello (stamp < 0) or a state packet, numbered as the master loop numbers them."""
        self.out.send(0.0, _state(self.seq, stamp), paced=False)
        self.seq += 1

    def address(self):
        return ("127.0.0.1", self.endpoint.port)


class Slave:
    """A slave's end: its endpoint (peer learnt), session and channels."""

    def __init__(self, secret=SECRET):
        self.endpoint = UdpEndpoint(0, None, "127.0.0.1")
        self.session = SlaveSession(LinkKeys(secret), 1000.0, QUIET_S, FORCE)
        self.inc = UdpChannel(self.endpoint, STATE, session=self.session)
        self.out = UdpChannel(self.endpoint, FORCE, session=self.session)


def _poll(channel: UdpChannel, until, timeout_s: float = 2.0):
    """Receive until ``until(newest)`` holds (bounded in time); the newest packet."""
    end = time.perf_counter() + timeout_s
    newest = None
    while time.perf_counter() < end:
        newest = channel.receive(time.perf_counter())
        if until(newest):
            return newest
        time.sleep(1e-3)
    return newest


def _refused(channel: UdpChannel, reason: str, count: int = 1) -> None:
    _poll(channel, lambda _: channel.rejected[reason] >= count)
    assert channel.rejected[reason] == count, channel.rejected


def _connected(master: Master, slave: Slave) -> None:
    """The handshake: hello, answer (reaches the master as seq -1), first state packet."""
    master.send(-1.0)
    assert _poll(slave.inc, lambda _: slave.session.pending) is None  # a hello never acts
    answer = _poll(master.inc, lambda rx: rx is not None)
    assert answer.seq == -1 and answer.stamp == -1.0 and not answer.payload.any()
    master.send(0.0)
    first = _poll(slave.inc, lambda rx: rx is not None)
    assert first.seq == master.seq - 1 and slave.session.current is not None


@pytest.fixture
def ends():
    made = []

    def make(secret=SECRET):
        slave = Slave(secret)
        master = Master(slave.endpoint.port, secret)
        made.extend((slave, master))
        return master, slave

    yield make
    for end in made:
        end.endpoint.close()


def test_the_handshake_agrees_one_session_pinned_to_both_addresses(ends):
    master, slave = ends()
    _connected(master, slave)
    m, s = master.session.current, slave.session.current
    assert m.halves == s.halves and m.halves[0] == master.session.half and m.halves[1] != 0
    assert s.address == master.address() and slave.endpoint.peer == master.address()
    assert m.address == ("127.0.0.1", slave.endpoint.port)
    slave.out.send(0.0, FORCE.compose(0, 0.0, f1=[1.0, 2.0], energy=0.0))
    assert _poll(master.inc, lambda rx: rx is not None and rx.seq == 0).payload[0] == 1.0
    assert slave.session.summary()["sessions"] == master.session.summary()["sessions"] == 1


def _genuine(master: Master, seq: int) -> bytes:
    return master.session.seal(STATE, _state(seq, 0.001 * seq))


def test_a_tampered_byte_a_replay_and_the_wrong_key_are_refused(ends):
    master, slave = ends()
    _connected(master, slave)
    data = bytearray(_genuine(master, 5))
    data[HEADER.size + 3] ^= 0x40  # one bit of x
    master.endpoint.send(bytes(data))
    _refused(slave.inc, "bad_mac")
    master.endpoint.send(_genuine(master, 5))
    assert _poll(slave.inc, lambda rx: rx.seq == 5).seq == 5
    master.endpoint.send(_genuine(master, 5))  # the same packet again
    _refused(slave.inc, "replay")
    forged = Master(slave.endpoint.port, secret=bytes(32))  # the right halves, another key
    forged.session.half, forged.endpoint = master.session.half, master.endpoint
    forged.session.current = forged.session.agreed(master.session.current.halves, None, 0.0)
    master.endpoint.send(forged.session.seal(STATE, _state(6, 0.006)))
    _refused(slave.inc, "bad_mac", 2)


def test_a_packet_of_the_other_direction_does_not_verify(ends):
    master, slave = ends()
    _connected(master, slave)
    # the slave's own direction's key, on a packet of the master's layout and session
    echoed = slave.session.seal(STATE, _state(9, 0.009))
    master.endpoint.send(echoed)
    _refused(slave.inc, "bad_mac")


def test_the_forged_last_sequence_number_changes_nothing_and_never_feeds_the_watchdog(ends):
    master, slave = ends(secret=None)  # no key: anyone can tag, the window still holds
    _connected(master, slave)
    before = slave.inc.last_delivery
    master.endpoint.send(_genuine(master, 2**64 - 1))  # from the master's own address
    _refused(slave.inc, "seq_jump")
    for junk in (b"x" * 300, _genuine(master, 0)):  # garbage, a replay of the first packet
        master.endpoint.send(junk)
    _poll(slave.inc, lambda _: sum(slave.inc.rejects()) >= 3)
    assert slave.inc.last_delivery == before  # nothing refused moved the watchdog's clock
    master.endpoint.send(_genuine(master, 2))
    assert _poll(slave.inc, lambda rx: rx.seq == 2).seq == 2  # the real master goes on


def test_a_strangers_first_packet_takes_no_slot_and_the_master_then_connects(ends):
    master, slave = ends(secret=None)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as stranger:
        stranger.bind(("127.0.0.1", 0))
        stranger.settimeout(2.0)
        fake = MasterSession(LinkKeys(), 1000.0)
        fake.current = fake.agreed((fake.half, 12345), None, 0.0)  # a guessed session
        to_slave = ("127.0.0.1", slave.endpoint.port)
        stranger.sendto(fake.seal(STATE, _state(0, 0.0)), to_slave)  # data before a hello
        stranger.sendto(fake.seal(STATE, _state(0, -1.0)), to_slave)  # a valid hello
        _poll(slave.inc, lambda _: slave.session.pending)
        answer = stranger.recv(1000)  # answered: but the stranger never completes
        assert len(answer) == FORCE.nbytes
        _refused(slave.inc, "wrong_session")
        _connected(master, slave)
        assert slave.session.current.address == master.address()
        stranger.sendto(_genuine(master, 7), to_slave)  # a genuine packet from elsewhere
        _refused(slave.inc, "stranger")


def test_a_restarted_master_is_let_in_once_the_first_is_quiet(ends):
    first, slave = ends()
    _connected(first, slave)
    force = 300  # the slave's packets to the first master: more than a jump allows at once
    for seq in range(force):
        slave.out.send(0.0, FORCE.compose(seq, 1e-3 * seq, f1=[0.0, 0.0], energy=0.0))
    second = Master(slave.endpoint.port)
    try:
        second.send(-1.0)  # while the first is live: not answered
        _refused(slave.inc, "busy")
        time.sleep(2 * QUIET_S)  # the first master is gone
        second.send(-1.0)
        _poll(slave.inc, lambda _: slave.session.pending)  # (the slave's loop polls)
        assert _poll(second.inc, lambda rx: rx is not None).seq == -1  # the answer
        second.send(0.0)  # its sequence numbers start low again (2 < the first's)
        rx = _poll(slave.inc, lambda rx: rx is not None and rx.seq == 2)
        assert rx.seq == 2 and slave.endpoint.peer == second.address()
        assert slave.session.current.halves[0] == second.session.half
        assert slave.session.summary()["sessions"] == 2 and slave.inc.wire_lost == 0
        first.send(0.003)  # the old master's packets are now another session's
        _refused(slave.inc, "wrong_session")
        # the slave numbers on (its loop's count): the new master's window starts at the answer
        slave.out.send(0.0, FORCE.compose(force, 0.3, f1=[1.0, 0.0], energy=0.0))
        assert _poll(second.inc, lambda rx: rx.seq == force).payload[0] == 1.0
    finally:
        second.endpoint.close()


def test_a_replayed_hello_of_an_old_master_never_completes(ends):
    master, slave = ends()
    old_hello = master.session.seal(STATE, _state(0, -1.0))
    _connected(master, slave)
    time.sleep(2 * QUIET_S)
    master.endpoint.send(old_hello)  # the session's own hello again: ignored
    _poll(slave.inc, lambda _: slave.session.handshakes >= 2)
    other = Master(slave.endpoint.port)
    try:
        hello = other.session.seal(STATE, _state(0, -1.0))
        other.endpoint.send(hello)
        _poll(slave.inc, lambda _: len(slave.session.pending) == 1)
        # the attacker has the hello's bytes but not the key: its state packet cannot verify
        forged = MasterSession(LinkKeys(bytes(32)), 1000.0, half=other.session.half)
        answer_halves = next(iter(slave.session.pending.values())).halves
        forged.current = forged.agreed(answer_halves, None, 0.0)
        other.endpoint.send(forged.seal(STATE, _state(1, 0.0)))
        _refused(slave.inc, "bad_mac")
        assert slave.session.current.halves[0] == master.session.half
    finally:
        other.endpoint.close()


def test_without_a_session_nothing_is_sent(ends):
    master, slave = ends()
    assert slave.session.seal(FORCE, FORCE.compose(0, 0.0, f1=[0, 0], energy=0)) is None
    assert master.session.seal(STATE, _state(0, 0.0)) is None  # only hellos before the answer
    assert np.frombuffer(master.session.seal(STATE, _state(0, -1.0))[8:24], "<u8")[1] == 0
