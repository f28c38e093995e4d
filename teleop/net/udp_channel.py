"""A one-way channel over a UDP socket, with the channel model applied on the receive side.

:class:`UdpEndpoint` owns one non-blocking socket of a site: it sends to the peer's address
and drains every pending datagram. :class:`UdpChannel` is the link's
:class:`~teleop.link.channel.Channel` over it (the same interface as the simulated channel,
so the sites run unchanged): ``send`` packs a packet (docs/network.md has the bytes) and
sends it; ``receive`` drains the socket, counts and drops what is not a packet of the
channel's layout (wrong version, truncated, other bytes: never an exception), and hands the
valid packets to the simulated channel's delay, jitter and loss model at their local
arrival time. The base class then keeps the newest packet by sequence number (older and
duplicate packets are dropped and counted): one receiver for both links.
"""

from __future__ import annotations

import socket
from typing import NamedTuple

import numpy as np

from teleop.errors import ConfigError
from teleop.link.packet import HEADER, MAGIC, VERSION, Packet, PacketLayout
from teleop.link.simulated_channel import ChannelParams, SimulatedChannel
from teleop.sites.layouts import MessageCodec

MAX_DATAGRAM = 65507  # largest UDP payload over IPv4 [bytes]
MAX_DRAIN = 10000  # datagrams read per receive at most (a flood cannot stall the loop)
RCVBUF = 1 << 20  # socket receive buffer asked for [bytes] (the kernel may cap it)
_SEQ_WINDOW = 4096  # sequence numbers remembered to tell a duplicate from a reordered one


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
        return out

    def learn(self, address: tuple) -> None:
        """Answer ``address`` from now on if no peer was given."""
        if self.peer is None:
            self.peer = address

    def close(self) -> None:
        """Close the socket."""
        self.sock.close()


class RejectCounts(NamedTuple):
    """Datagrams that were not packets of the channel's layout."""

    wrong_version: int
    truncated: int
    garbage: int


class UdpChannel(SimulatedChannel):
    """One direction of the link over a UDP endpoint (one end used per process).

    Args:
        endpoint: The site's socket.
        layout: The packets' layout, or a codec of messages that answers like one
            (:class:`~teleop.sites.layouts.MessageCodec`): the receiver checks arriving
            bytes against it.
        impairment: Delay, jitter and loss applied on the receive side (default: none).
        rng: Generator of the impairment (seeded by the caller).
    """

    def __init__(
        self,
        endpoint: UdpEndpoint,
        layout: PacketLayout | MessageCodec,
        impairment: ChannelParams | None = None,
        rng: np.random.Generator | None = None,
    ):
        params = ChannelParams() if impairment is None else impairment
        super().__init__(params, np.random.default_rng(0) if rng is None else rng)
        self.endpoint, self.layout = endpoint, layout
        self.last_delivery: float | None = None  # receive time of the newest delivery [s]
        self.arrived = 0  # valid datagrams off the wire
        self.wrong_version = self.truncated = self.garbage = 0
        self._seen: set[int] = set()
        self._max_seq = -1
        self._unique = 0
        self._first_seq: int | None = None

    def _transmit(self, t: float, packet: Packet) -> None:
        self.endpoint.send(self.layout.pack(packet))

    def _arrivals(self, t: float) -> list[Packet]:
        for data, address in self.endpoint.drain():
            packet = self._parse(data)
            if packet is None:
                continue
            self.endpoint.learn(address)
            self._book(packet.seq)
            super()._transmit(t, packet)  # the channel model, at the arrival time t
        delivered = super()._arrivals(t)
        if delivered:
            self.last_delivery = t
        return delivered

    def _parse(self, data: bytes) -> Packet | None:
        """The packet in ``data``, or None (counted by reason)."""
        if len(data) < HEADER.size:
            self.truncated += 1
            return None
        magic, version, kind, count, _, _ = HEADER.unpack_from(data)
        if magic != MAGIC:
            self.garbage += 1
            return None
        if version != VERSION:
            self.wrong_version += 1
            return None
        if kind != self.layout.kind or count != self.layout.size:
            self.garbage += 1
            return None
        if len(data) != self.layout.nbytes:
            self.truncated += 1 if len(data) < self.layout.nbytes else 0
            self.garbage += 1 if len(data) > self.layout.nbytes else 0
            return None
        return self.layout.unpack(data)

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
            return 0
        return max(0, self._max_seq - self._first_seq + 1 - self._unique)

    def rejects(self) -> RejectCounts:
        """Datagrams counted and ignored so far."""
        return RejectCounts(self.wrong_version, self.truncated, self.garbage)
