"""A one-way channel over a UDP socket, with the channel model applied on the receive side.

:class:`UdpEndpoint` owns one non-blocking socket of a site: it sends to the peer's address
and drains every pending datagram. :class:`UdpChannel` is the link's
:class:`~teleop.link.channel.Channel` over it (the same interface as the simulated channel,
so the sites run unchanged): ``send`` packs a packet in the site's session (halves and tag,
docs/network.md has the bytes) and sends it; ``receive`` drains the socket and refuses,
counted by reason and never with an exception, every datagram that is not a packet of the
channel's layout (wrong version, truncated, other bytes), not of the session or not from its
peer, not authentic, a replay or a jump (:mod:`teleop.link.session`), or whose values fail
the checks (:mod:`teleop.link.packet_checks`). A refused datagram never reaches the loop nor
its watchdog. The hellos and answers of the handshake go to the session; the valid packets
go to the simulated channel's delay, jitter and loss model at their local arrival time. The
base class then keeps the newest packet by sequence number (older and duplicate packets are
dropped and counted): one receiver for both links.
"""

from __future__ import annotations

import math
import socket
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from teleop.errors import ConfigError
from teleop.link.packet import HEADER, MAGIC, VERSION, Packet, PacketLayout
from teleop.link.session import DELIVER, DROP, LinkSession
from teleop.link.simulated_channel import ChannelParams, SimulatedChannel
from teleop.sites.layouts import MessageCodec

MAX_DATAGRAM = 65507  # largest UDP payload over IPv4 [bytes]
MAX_DRAIN = 10000  # datagrams read per receive at most (a flood cannot stall the loop)
RCVBUF = 1 << 20  # socket receive buffer asked for [bytes] (the kernel may cap it)
_SEQ_WINDOW = 4096  # sequence numbers remembered to tell a duplicate from a reordered one
HANDSHAKE_SEQ = -1  # the sequence number an answer reaches the master's loop with


MAX_PORT = 65535  # highest UDP port number


def _checked_port(listen_port) -> int:
    """The port to bind, or a :class:`ConfigError` naming ``--listen`` (valid 0-65535)."""
    if isinstance(listen_port, bool) or not isinstance(listen_port, int | np.integer):
        raise ConfigError(f"--listen {listen_port!r}: give a UDP port number 0-{MAX_PORT}")
    if not 0 <= listen_port <= MAX_PORT:
        raise ConfigError(
            f"--listen {listen_port}: not a UDP port; give a port 0-{MAX_PORT} (0: any free port)"
        )
    return int(listen_port)


class UdpEndpoint:
    """One site's UDP socket.

    Args:
        listen_port: Local port to bind (0: any free port).
        peer: The peer's (host, port), or None to answer whoever sends the first valid
            packet (the slave site).
        host: Local address to bind ("0.0.0.0": every interface).
    """

    def __init__(
        self, listen_port: int = 0, peer: tuple[str, int] | None = None, host: str = "0.0.0.0"
    ):
        port = _checked_port(listen_port)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.bind((host, port))
        except OSError as err:
            self.sock.close()
            raise ConfigError(
                f"--host {host} --listen {listen_port}: cannot bind a UDP socket there "
                f"({err.strerror or err}); give an address of this machine (0.0.0.0: all) and "
                "a free port (0: any)"
            ) from None
        self.sock.setblocking(False)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RCVBUF)
        self.peer = peer
        self.send_errors = 0
        self.datagrams = 0  # every datagram read from the socket, valid or not

    @property
    def port(self) -> int:
        """The bound local port."""
        return self.sock.getsockname()[1]

    def send(self, data: bytes) -> bool:
        """Send to the peer; False if there is no peer yet or the send failed (counted)."""
        if self.peer is None:
            return False
        try:
            self.sock.sendto(data, self.peer)
            return True
        except OSError:
            self.send_errors += 1
            return False

    def drain(self) -> list[tuple[bytes, tuple]]:
        """Every datagram waiting in the socket (at most MAX_DRAIN), with its sender."""
        out = []
        while len(out) < MAX_DRAIN:
            try:
                out.append(self.sock.recvfrom(MAX_DATAGRAM))
            except (BlockingIOError, InterruptedError):
                break
            except OSError:  # e.g. an ICMP port-unreachable reported on the socket
                self.send_errors += 1
        self.datagrams += len(out)
        return out

    def send_to(self, data: bytes, address: tuple) -> None:
        """Send to ``address`` (a hello's answer); a failure is counted."""
        try:
            self.sock.sendto(data, address)
        except OSError:
            self.send_errors += 1

    def learn(self, address: tuple) -> None:
        """Send to ``address`` from now on (the peer a new session is pinned to)."""
        self.peer = address

    def close(self) -> None:
        """Close the socket."""
        self.sock.close()


class RejectCounts(NamedTuple):
    """Datagrams refused, by reason (docs/network.md, section 2; summary.json: ``rejected``)."""

    wrong_version: int  # another version of the layout
    truncated: int  # shorter than the header or the layout
    garbage: int  # another magic, kind or value count, or longer than the layout
    non_finite: int  # a NaN or an infinity in the stamp or the payload
    out_of_range: int  # a value outside the checks' bounds (teleop.link.packet_checks)
    wrong_session: int  # not the halves of the session (or of a pending one)
    stranger: int  # the session's halves from another address than its peer's
    bad_mac: int  # a tag that does not verify
    replay: int  # a sequence number accepted already, or too far behind the newest
    seq_jump: int  # a sequence number too far ahead of the newest
    busy: int  # a new master's hello or packet while the current session is live


class UdpChannel(SimulatedChannel):
    """One direction of the link over a UDP endpoint (one end used per process).

    Args:
        endpoint: The site's socket.
        layout: The packets' layout, or a codec of messages that answers like one
            (:class:`~teleop.sites.layouts.MessageCodec`): the receiver checks arriving
            bytes against it.
        impairment: Delay, jitter and loss applied on the receive side (default: none).
        rng: Generator of the impairment (seeded by the caller).
        session: The site's session (:mod:`teleop.link.session`), shared by both channels.
        checks: The checks of a received payload (flat float64 values, the sender's stamp
            [s]) returning None or why it is refused (:mod:`teleop.link.packet_checks`).
    """

    def __init__(
        self,
        endpoint: UdpEndpoint,
        layout: PacketLayout | MessageCodec,
        impairment: ChannelParams | None = None,
        rng: np.random.Generator | None = None,
        *,
        session: LinkSession,
        checks: Callable[[np.ndarray, float], str | None] | None = None,
    ):
        params = ChannelParams() if impairment is None else impairment
        super().__init__(params, np.random.default_rng(0) if rng is None else rng)
        self.endpoint, self.layout = endpoint, layout
        self.session, self.checks = session, checks
        self._shape = (layout.kind, layout.size, layout.nbytes)  # what a datagram must be
        self.last_delivery: float | None = None  # receive time of the newest delivery [s]
        self.arrived = 0  # valid datagrams off the wire
        self.rejected = dict.fromkeys(RejectCounts._fields, 0)
        self._generation = session.generation  # the session the books below are of
        self._lost_before = 0  # wire losses of earlier sessions
        self._new_books()

    def _new_books(self) -> None:
        """Sequence books of a new session (its numbers start again)."""
        self._seen: set[int] = set()
        self._max_seq = -1
        self._unique = 0
        self._first_seq: int | None = None

    def _transmit(self, t: float, packet: Packet) -> None:
        data = self.session.seal(self.layout, packet)
        if data is not None:  # (nothing goes out before a session)
            self.endpoint.send(data)

    def _arrivals(self, t: float) -> list[Packet]:
        for data, address in self.endpoint.drain():
            packet = self._admitted(data, address, t)
            if packet is None:
                continue
            if packet.seq != HANDSHAKE_SEQ:
                self._book(packet.seq)
            super()._transmit(t, packet)  # the channel model, at the arrival time t
        delivered = super()._arrivals(t)
        if delivered:
            self.last_delivery = t
        return delivered

    def _admitted(self, data: bytes, address: tuple, t: float) -> Packet | None:
        """The packet in ``data`` if it passes every check, else None (counted by reason)."""
        header = self._header(data)
        if header is None:
            return None
        count, halves, seq, stamp = header[3], header[4:6], header[6], header[7]
        screened = self.session.screen(halves, seq, stamp, data, address, t)
        reason = screened.reason
        if reason is None and self.checks is not None:
            payload = np.frombuffer(data, dtype="<f8", count=count, offset=HEADER.size)
            reason = self.checks(payload, stamp)
        if reason is not None:
            self.rejected[reason] += 1
            return None
        action, reply = self.session.admit(screened, seq, t)
        if reply is not None:
            self.endpoint.send_to(reply, address)
        if self.session.generation != self._generation:
            self._new_session()
        if action == DROP:
            return None
        packet = self.layout.unpack(data)
        return packet if action == DELIVER else packet._replace(seq=HANDSHAKE_SEQ)

    def _header(self, data: bytes) -> tuple | None:
        """The header of a datagram of the channel's layout, or None (counted by reason)."""
        if len(data) < HEADER.size:
            self.rejected["truncated"] += 1
            return None
        header = HEADER.unpack_from(data)
        reason = self._format_reason(header, len(data))
        if reason is None:
            return header
        self.rejected[reason] += 1
        return None

    def _format_reason(self, header: tuple, size: int) -> str | None:
        """Why a datagram of ``size`` bytes with this header is not of the layout, or None."""
        magic, version, kind, count = header[:4]
        layout_kind, layout_size, nbytes = self._shape
        if magic != MAGIC:
            return "garbage"
        if version != VERSION:
            return "wrong_version"
        if kind != layout_kind or count != layout_size or size > nbytes:
            return "garbage"
        if size < nbytes:
            return "truncated"
        return None if math.isfinite(header[7]) else "non_finite"  # the stamp

    def _new_session(self) -> None:
        """The session changed (a restarted peer): forget the old one's packets and numbers.

        What is still in flight in the channel model and the newest packet held belong to the
        old session (its sequence numbers would hide the new one's); the endpoint now sends
        to the new session's peer (the slave).
        """
        self._generation = self.session.generation
        self._lost_before = self.wire_lost
        self._new_books()
        self._in_flight.clear()  # SimulatedChannel's queue
        self._newest = None  # Channel's newest packet
        if self.session.pins_peer:
            self.endpoint.learn(self.session.current.address)

    def _book(self, seq: int) -> None:
        """Count distinct sequence numbers (for the wire loss)."""
        self.arrived += 1
        if self._first_seq is None or seq < self._first_seq:
            self._first_seq = seq
        if seq not in self._seen:
            self._seen.add(seq)
            self._unique += 1
            if len(self._seen) > 2 * _SEQ_WINDOW:
                floor = self._max_seq - _SEQ_WINDOW
                self._seen = {s for s in self._seen if s > floor}
        self._max_seq = max(self._max_seq, seq)

    @property
    def wire_lost(self) -> int:
        """Sequence numbers between the lowest and the highest seen that never arrived."""
        if self._first_seq is None:
            return self._lost_before
        return self._lost_before + max(0, self._max_seq - self._first_seq + 1 - self._unique)

    def rejects(self) -> RejectCounts:
        """Datagrams counted and refused so far, by reason."""
        return RejectCounts(**self.rejected)
