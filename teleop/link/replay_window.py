"""The receiver's window of sequence numbers: replays and jumps refused (docs/network.md).

Within a session the receiver remembers the newest sequence number it accepted and which of
the WINDOW numbers below it it has accepted (a bit mask, as IPsec and DTLS do). A packet
is refused as a ``replay`` if its number was accepted already or lies WINDOW or more below
the newest, and as a ``seq_jump`` if it lies further above the newest than the sender could
have counted since: JUMP_SLACK numbers plus RATE_MARGIN times the sender's packet rate
times the time since the newest arrived. A refused packet leaves the window as it was (it
is marked only once every check of the packet has passed: :meth:`ReplayWindow.mark`).
"""

from __future__ import annotations

WINDOW = 1024  # sequence numbers below the newest that are remembered
JUMP_SLACK = 256  # a packet may lead the newest by this many numbers at any time
RATE_MARGIN = 2.0  # ... plus this many times what the sender's rate counts meanwhile
_MASK = (1 << WINDOW) - 1


class ReplayWindow:
    """Accepted sequence numbers of one direction of one session.

    Args:
        rate_hz: The sender's packet rate at most [Hz] (its control rate).
        newest: The newest number already taken (-1: none), e.g. the hello's.
        t: When it arrived [s] (the receiver's clock).
    """

    def __init__(self, rate_hz: float, newest: int = -1, t: float = 0.0):
        self.rate_hz = rate_hz
        self.newest = newest
        self._t = t
        self._seen = 1 if newest >= 0 else 0  # bit i: newest - i was accepted

    def verdict(self, seq: int, t: float) -> str | None:
        """None if ``seq`` arriving at t [s] may be accepted, else ``replay`` or ``seq_jump``."""
        if seq > self.newest:
            allowed = JUMP_SLACK + RATE_MARGIN * self.rate_hz * max(0.0, t - self._t)
            return "seq_jump" if seq - self.newest > allowed else None
        back = self.newest - seq
        if back >= WINDOW or (self._seen >> back) & 1:
            return "replay"
        return None

    def mark(self, seq: int, t: float) -> None:
        """Take ``seq`` (arrived at t [s], its :meth:`verdict` None)."""
        if seq > self.newest:
            shift = seq - self.newest
            self._seen = ((self._seen << shift) | 1) & _MASK if shift < WINDOW else 1
            self.newest, self._t = seq, t
        else:
            self._seen |= 1 << (self.newest - seq)
