"""Sessions of the UDP link: the handshake, the session id, the pinned peer (docs/network.md).

A session is named by two random 64-bit halves, the master's and the slave's, that every
packet carries; its packets are tagged with keys derived from the user's secret, the halves
and the direction (:class:`~teleop.link.auth.LinkKeys`), and come from one address only.

1. The master picks its half m and, while it waits, sends *hellos*: state packets with a
   negative stamp, halves (m, 0), tagged with the hello key.
2. The slave answers an authentic hello whose values pass the checks with an *answer*: a
   force packet of zeros, stamp -1, halves (m, s) with s its own random half, numbered with
   the slave's next sequence number, tagged with the session's slave -> master key. It keeps
   (m, s) pending, pinned to the hello's address, its window starting at the hello's number.
3. The master takes the first authentic answer that carries its half: the session (m, s),
   pinned to the answer's address, its window starting at the answer's number (a slave that
   served another master before counts on from there). Its state packets carry (m, s).
4. The slave's first authentic state packet of a pending session makes it the session (its
   loop starts there); only then does a packet act on the slave.

A packet of the session must come from the pinned address (else ``stranger``), carry the
session's halves (else ``wrong_session``), verify (else ``bad_mac``) and pass the replay
window (:mod:`teleop.link.replay_window`). A restarted master (a new half) is answered only
once the current session is quiet, no packet accepted for ``quiet_s`` (the watchdog time):
a live session is never taken over, and a replayed hello never completes a session (the
state packets that would complete it need the slave's new half and its key).
"""

from __future__ import annotations

import secrets
import time
from collections import OrderedDict
from typing import NamedTuple

import numpy as np

from teleop.link.auth import MASTER_TO_SLAVE, SLAVE_TO_MASTER, LinkKeys, verified
from teleop.link.packet import Packet, PacketLayout
from teleop.link.replay_window import ReplayWindow

ANSWER_STAMP = -1.0  # the stamp of the slave's answer to a hello [s]
PENDING_MAX = 8  # hellos of distinct masters answered and remembered at once
DELIVER, HANDSHAKE, DROP = "deliver", "handshake", "drop"  # what a receiver does with a packet


def random_half() -> int:
    """A random, non-zero session half (64 bits from the OS's generator)."""
    return secrets.randbits(64) or 1


class Agreed:
    """One session as one site holds it.

    Attributes:
        halves: (master's half, slave's half).
        address: The peer's (host, port) the session is pinned to.
        rx_key, tx_key: The MAC keys of the directions this site receives and sends.
        window: The accepted sequence numbers of what this site receives.
        last_t: When this site last accepted a packet of the session [s].
        data_seen: Whether a packet other than a handshake was accepted.
    """

    __slots__ = ("halves", "address", "rx_key", "tx_key", "window", "last_t", "data_seen")

    def __init__(self, halves, address, rx_key: bytes, tx_key: bytes, window: ReplayWindow, t):
        self.halves, self.address = halves, address
        self.rx_key, self.tx_key, self.window = rx_key, tx_key, window
        self.last_t, self.data_seen = t, False


class Screened(NamedTuple):
    """A datagram's verdict before its values are checked.

    Attributes:
        reason: Why it is refused (a ``rejected`` key), or None.
        step: ``"data"``, ``"hello"``, ``"answer"`` or ``"ignored"`` (a handshake repeat).
        agreed: The session it belongs to (None for a hello of a new master, or refused).
    """

    reason: str | None
    step: str
    agreed: Agreed | None = None


def _refused(reason: str) -> Screened:
    return Screened(reason, "refused")


class LinkSession:
    """What both ends share: the keys, the current session, the counters.

    Args:
        keys: The link's keys.
        rate_hz: The peer's packet rate at most [Hz] (its control rate): the replay window's.
        quiet_s: How long the current session must be silent before a new one may start [s].
    """

    pins_peer = False  # whether the endpoint sends to the session's address (the slave)
    _rx_direction, _tx_direction = SLAVE_TO_MASTER, MASTER_TO_SLAVE

    def __init__(self, keys: LinkKeys, rate_hz: float, quiet_s: float = 0.05):
        self.keys, self.rate_hz, self.quiet_s = keys, rate_hz, quiet_s
        self.current: Agreed | None = None
        self.generation = 0  # sessions taken so far
        self.handshakes = 0  # authentic hellos and answers taken (never handed to a loop)

    def agreed(self, halves: tuple[int, int], address, t: float, newest: int = -1) -> Agreed:
        """A session with its keys derived and an empty window (``newest`` taken at t [s])."""
        derive = self.keys.derive
        rx, tx = derive(self._rx_direction, *halves), derive(self._tx_direction, *halves)
        return Agreed(halves, address, rx, tx, ReplayWindow(self.rate_hz, newest, t), t)

    def take(self, agreed: Agreed, t: float) -> None:
        """Make ``agreed`` the current session (at time t [s])."""
        self.current = agreed
        agreed.last_t = t
        self.generation += 1

    def seal(self, layout: PacketLayout, packet: Packet) -> bytes | None:
        """The packet's bytes in the current session (None: no session yet, not sent)."""
        a = self.current
        return None if a is None else layout.pack(packet, a.halves, a.tx_key)

    def admit(self, screened: Screened, seq: int, t: float) -> tuple[str, bytes | None]:
        """Take a screened packet whose values passed: (DELIVER/HANDSHAKE/DROP, reply)."""
        a = screened.agreed
        if screened.step == "ignored":
            self.handshakes += 1
            return DROP, None
        a.window.mark(seq, t)
        a.last_t, a.data_seen = t, True
        return DELIVER, None

    def _data(self, a: Agreed, data: bytes, address, seq: int, t: float) -> Screened:
        """The verdict on a data packet of session ``a``: address, tag, window."""
        if address != a.address:
            return _refused("stranger")
        if not verified(a.rx_key, data):
            return _refused("bad_mac")
        reason = a.window.verdict(seq, t)
        return _refused(reason) if reason else Screened(None, "data", a)

    def summary(self) -> dict:
        """The summary's ``session`` block."""
        a = self.current
        return {
            "authenticated": self.keys.authenticated,
            "sessions": self.generation,
            "id": None if a is None else f"{a.halves[0]:016x}-{a.halves[1]:016x}",
            "handshake_packets": self.handshakes,
        }


class MasterSession(LinkSession):
    """The master's end: it says hello and takes the slave's answer (module docstring).

    Args:
        keys, rate_hz, quiet_s: As :class:`LinkSession`.
        half: The master's half (default: random).
    """

    def __init__(self, keys: LinkKeys, rate_hz: float, quiet_s: float = 0.05, half=None):
        super().__init__(keys, rate_hz, quiet_s)
        self.half = random_half() if half is None else half

    def seal(self, layout: PacketLayout, packet: Packet) -> bytes | None:
        """A hello (negative stamp) with the halves (m, 0) and the hello key, else as the base."""
        if packet.stamp < 0:
            return layout.pack(packet, (self.half, 0), self.keys.hello)
        return super().seal(layout, packet)

    def screen(self, halves, seq: int, stamp: float, data: bytes, address, t: float) -> Screened:
        """The verdict on a force packet from ``address`` arriving at t [s]."""
        m, s = halves
        a = self.current
        if m != self.half or s == 0 or (a is not None and s != a.halves[1]):
            return _refused("wrong_session")
        if stamp >= 0:
            return _refused("wrong_session") if a is None else self._data(a, data, address, seq, t)
        candidate = a if a is not None else self.agreed(halves, address, t)
        if address != candidate.address:
            return _refused("stranger")
        if not verified(candidate.rx_key, data):
            return _refused("bad_mac")
        return Screened(None, "ignored" if candidate.data_seen else "answer", candidate)

    def admit(self, screened: Screened, seq: int, t: float) -> tuple[str, bytes | None]:
        """An answer makes the session (and reaches the loop as a handshake), else the base."""
        if screened.step != "answer":
            return super().admit(screened, seq, t)
        a = screened.agreed
        if a is not self.current:  # the slave's packets are numbered on from the answer's
            a.window = ReplayWindow(self.rate_hz, seq - 1, t)
            self.take(a, t)
        self.handshakes += 1
        return HANDSHAKE, None


class SlaveSession(LinkSession):
    """The slave's end: it answers hellos and takes a session at its first state packet.

    Args:
        keys, rate_hz, quiet_s: As :class:`LinkSession`.
        answer_layout: The force packets' layout (an answer is one of zeros).
        allowed: The only address a hello may come from (``--peer``), or None: any.
    """

    pins_peer = True
    _rx_direction, _tx_direction = MASTER_TO_SLAVE, SLAVE_TO_MASTER

    def __init__(self, keys: LinkKeys, rate_hz: float, quiet_s: float,
                 answer_layout: PacketLayout, allowed=None):  # fmt: skip
        super().__init__(keys, rate_hz, quiet_s)
        self.answer_layout, self.allowed = answer_layout, allowed
        self.pending: OrderedDict[int, Agreed] = OrderedDict()
        self._zeros = np.zeros(answer_layout.size)
        self._next_seq = 0  # the number of the slave's next packet (an answer's number)

    def seal(self, layout: PacketLayout, packet: Packet) -> bytes | None:
        """As the base; the packet's number is remembered (the next answer's is after it)."""
        data = super().seal(layout, packet)
        if data is not None:
            self._next_seq = packet.seq + 1
        return data

    def _quiet(self, t: float) -> bool:
        """No session yet, or none of its packets for longer than ``quiet_s`` at t [s]."""
        return self.current is None or t - self.current.last_t > self.quiet_s

    def screen(self, halves, seq: int, stamp: float, data: bytes, address, t: float) -> Screened:
        """The verdict on a state packet (or a hello) from ``address`` arriving at t [s]."""
        if stamp < 0:
            return self._hello(halves, seq, data, address, t)
        a = self.current
        if a is None or a.halves != halves:
            a = self.pending.get(halves[0])
            if a is None or a.halves != halves:
                return _refused("wrong_session")
            if not self._quiet(t):
                return _refused("busy")
        return self._data(a, data, address, seq, t)

    def _hello(self, halves, seq: int, data: bytes, address, t: float) -> Screened:
        """The verdict on a hello: its session is the pending one of its half, or a new one."""
        m, s = halves
        if s != 0:
            return _refused("wrong_session")
        if self.allowed is not None and address != self.allowed:
            return _refused("stranger")
        if not verified(self.keys.hello, data):
            return _refused("bad_mac")
        if self.current is not None and m == self.current.halves[0]:
            return Screened(None, "ignored")  # a hello sent before the master had the answer
        if not self._quiet(t):
            return _refused("busy")  # a session is live: a second master is not let in
        a = self.pending.get(m)
        if a is None:
            a = self.agreed((m, random_half()), address, t, seq)
        elif address != a.address:
            return _refused("stranger")
        return Screened(None, "hello", a)

    def admit(self, screened: Screened, seq: int, t: float) -> tuple[str, bytes | None]:
        """Answer a hello (the reply), or take a state packet (a pending one: the session)."""
        if screened.step == "hello":
            return DROP, self._answer(screened.agreed)
        a = screened.agreed
        if screened.step == "data" and a is not self.current:
            self.pending.clear()
            self.take(a, t)
        return super().admit(screened, seq, t)

    def _answer(self, a: Agreed) -> bytes:
        """The answer to a hello of the pending session ``a`` (kept pending, the oldest dropped)."""
        if self.pending.setdefault(a.halves[0], a) is a:
            while len(self.pending) > PENDING_MAX:
                self.pending.popitem(last=False)
        self.handshakes += 1
        answer = Packet(self._next_seq, ANSWER_STAMP, self._zeros)
        return self.answer_layout.pack(answer, a.halves, a.tx_key)


def agreed_pair(keys: LinkKeys, rate_hz: float, quiet_s: float, answer_layout: PacketLayout,
                master_address, slave_address) -> tuple[MasterSession, SlaveSession]:  # fmt: skip
    """A master's and a slave's session that already agree (in-process loops and tests)."""
    master = MasterSession(keys, rate_hz, quiet_s)
    slave = SlaveSession(keys, rate_hz, quiet_s, answer_layout)
    halves, t = (master.half, random_half()), time.perf_counter()
    master.take(master.agreed(halves, slave_address, t), t)
    slave.take(slave.agreed(halves, master_address, t), t)
    return master, slave
