"""One-way channels: the interface shared by the simulated and a real link, and its receiver.

A :class:`Channel` takes packets at one end (``send``) and hands out the newest packet that
has arrived at the other (``receive``). The receiver keeps the packet with the highest
sequence number seen so far and holds it until a newer one arrives; an older packet that
arrives late (reordered by jitter) is dropped and counted; a listener (:attr:`Channel.passed_over`)
is still handed every packet that arrived and will never be the newest. Subclasses only say when
packets arrive: :class:`~teleop.link.simulated_channel.SimulatedChannel` from a delay, jitter and
loss model, a UDP channel from a socket.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import NamedTuple

from teleop.errors import ConfigError
from teleop.link.packet import Packet


class ChannelStats(NamedTuple):
    """Packet counters of one channel.

    Attributes:
        sent: Packets the sender put on the channel.
        lost: Packets the channel lost (never arrive).
        late_dropped: Packets that arrived after a newer one and were dropped.
        delivered: Packets that became the receiver's newest.
    """

    sent: int
    lost: int
    late_dropped: int
    delivered: int


class Channel(ABC):
    """A one-way packet channel at a packet rate.

    Args:
        rate_hz: Packets per second the sender puts on the channel [Hz], or None to send
            at every ``send`` call. Below the control rate the sender sends only at the
            ticks where a new packet period has begun (every k-th tick).

    Attributes:
        passed_over: None, or called with each packet that :meth:`receive` takes off the
            channel but never hands out: one older than the newest (late, or a duplicate),
            or one a newer packet passed within the same call (an energy tank credits
            these, docs/delay.md, section 5). It survives :meth:`reset`.
    """

    def __init__(self, rate_hz: float | None = None):
        if rate_hz is not None and not (math.isfinite(rate_hz) and rate_hz > 0):
            raise ConfigError(f"link rate_hz = {rate_hz!r} must be a positive number of Hz")
        self.rate_hz = rate_hz
        self.passed_over: Callable[[Packet], None] | None = None
        self.reset()

    def reset(self) -> None:
        """A new run: no packet sent or received, the counters at zero."""
        self._next_slot = 0
        self._newest: Packet | None = None
        self.sent = self.lost = self.late_dropped = self.delivered = 0

    def ready(self, t: float) -> bool:
        """Whether a packet sent at time t [s] would go out (its packet period has begun)."""
        if self.rate_hz is None:
            return True
        return math.floor(t * self.rate_hz + 1e-6) >= self._next_slot

    def send(self, t: float, packet: Packet, paced: bool = True) -> bool:
        """Offer a packet at the sender's time t [s]; whether it went out (see :meth:`ready`).

        ``paced=False``: out at once, outside the packet rate's slots (a site's hello while it
        waits for its peer).
        """
        rate = self.rate_hz
        if rate is not None and paced:
            slot = math.floor(t * rate + 1e-6)
            if slot < self._next_slot:
                return False
            self._next_slot = slot + 1
        self.sent += 1
        self._transmit(t, packet)
        return True

    def receive(self, t: float) -> Packet | None:
        """The newest packet that has arrived by time t [s] (None before the first).

        The others that arrived since the last call go to :attr:`passed_over`, if set.
        """
        arrivals = self._arrivals(t)
        for packet in arrivals:
            if self._newest is None or packet.seq > self._newest.seq:
                self._newest = packet
                self.delivered += 1
            else:
                self.late_dropped += 1
        if self.passed_over is not None:
            for packet in arrivals:
                if packet is not self._newest:
                    self.passed_over(packet)
        return self._newest

    def stats(self) -> ChannelStats:
        """The packet counters so far."""
        return ChannelStats(self.sent, self.lost, self.late_dropped, self.delivered)

    @abstractmethod
    def _transmit(self, t: float, packet: Packet) -> None:
        """Put one packet on the wire at time t [s] (count losses in ``self.lost``)."""

    @abstractmethod
    def _arrivals(self, t: float) -> list[Packet]:
        """The packets that arrived by time t [s] since the last call, in arrival order."""


class Link(NamedTuple):
    """The two one-way channels between the master site and the slave site.

    Attributes:
        master_to_slave: Carries the master's state to the slave site.
        slave_to_master: Carries the task force back to the master site.
    """

    master_to_slave: Channel
    slave_to_master: Channel
