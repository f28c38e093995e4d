"""A simulated one-way channel: delay, jitter, independent and burst loss (docs/delay.md).

Each packet that goes out takes, from the channel's own seeded generator, two uniforms
(independent loss, Gilbert-Elliott state) and one standardized jitter sample of the chosen
distribution. They are drawn in blocks of ``DRAW_BLOCK`` packets (the uniforms of the block,
then its jitter samples), so the same seed gives the same run bit for bit, and the draws
of a packet do not depend on the delay, loss or burst parameters.

- Delay: a packet sent at t arrives at ``t + max(0, delay + e)``, with e of mean 0 and
  standard deviation ``jitter`` [s]: ``uniform`` on [-sqrt(3) j, sqrt(3) j], ``normal``
  N(0, j^2), ``exponential`` Exp(mean j) - j (long tail of late packets). The clip at 0
  (no packet arrives before it is sent) only matters when jitter is comparable to delay.
- Loss: independently with probability ``loss``; and while the Gilbert-Elliott chain is in
  its bad state. The chain steps once per packet: good -> bad with probability
  ``burst_enter``, bad -> good with ``burst_leave``. Bursts then last 1 / burst_leave
  packets on average and the chain's stationary loss rate is enter / (enter + leave).
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from teleop.errors import ConfigError, listing
from teleop.jit.channel_kernel import block_delays
from teleop.link.channel import Channel, Link
from teleop.link.packet import Packet

JITTERS = ("uniform", "normal", "exponential")
ARRIVAL_TOLERANCE_S = 1e-9  # a packet due at t arrives at the tick t despite round-off [s]
DRAW_BLOCK = 1024  # packets whose random numbers are drawn at once


@dataclass(frozen=True)
class ChannelParams:
    """Parameters of one direction of the link.

    Attributes:
        delay_s: Mean one-way delay [s].
        jitter_s: Standard deviation of the delay [s].
        jitter: Jitter distribution: ``"uniform"``, ``"normal"`` or ``"exponential"``.
        loss: Probability that a packet is lost independently of the others.
        burst_enter: Gilbert-Elliott probability good -> bad per packet (0: no bursts).
        burst_leave: Gilbert-Elliott probability bad -> good per packet.
        rate_hz: Packet rate [Hz], or None to send at every control tick.
    """

    delay_s: float = 0.0
    jitter_s: float = 0.0
    jitter: str = "uniform"
    loss: float = 0.0
    burst_enter: float = 0.0
    burst_leave: float = 1.0
    rate_hz: float | None = None

    def __post_init__(self):
        for key in ("delay_s", "jitter_s"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"link {key} = {value!r} must be a finite number >= 0")
        if self.jitter not in JITTERS:
            raise ConfigError(f"link jitter = {self.jitter!r} is not known; use {listing(JITTERS)}")
        for key in ("loss", "burst_enter"):
            value = getattr(self, key)
            if not 0 <= value < 1:
                raise ConfigError(f"link {key} = {value!r} must be a probability in [0, 1)")
        if not 0 < self.burst_leave <= 1:
            raise ConfigError(f"link burst_leave = {self.burst_leave!r} must be in (0, 1]")

    @property
    def ideal(self) -> bool:
        """No delay, no jitter, no loss: every packet arrives at the tick it was sent."""
        return self.delay_s == self.jitter_s == self.loss == self.burst_enter == 0


class SimulatedChannel(Channel):
    """One direction of a simulated link.

    Args:
        params: Delay, jitter, loss and rate.
        rng: The channel's own random generator (seeded by the caller).
    """

    def __init__(self, params: ChannelParams, rng: np.random.Generator):
        self.params = params
        self._rng = rng
        self._rng_start = rng.bit_generator.state  # so that a reset replays the same draws
        super().__init__(params.rate_hz)

    def reset(self) -> None:
        """A new run: nothing in flight, the generator back at its start (the same draws)."""
        super().reset()
        self._rng.bit_generator.state = self._rng_start
        self._bad = False
        self._in_flight: list[tuple[float, int, Packet]] = []
        self._order = 0
        self._delays: list[float] = []

    def _transmit(self, t: float, packet: Packet) -> None:
        if not self._delays:
            self._delays = self._delay_block()
        delay = self._delays.pop()
        if delay < 0.0:  # lost
            self.lost += 1
            return
        heapq.heappush(self._in_flight, (t + delay, self._order, packet))
        self._order += 1

    def _delay_block(self) -> list[float]:
        """The next DRAW_BLOCK packets' delays [s] (LOST: lost), the block's first packet last.

        The draws of the block: the uniforms (u_loss, u_state) of each packet, then its
        jitter samples e of mean 0 and deviation 1 (:mod:`teleop.jit.channel_kernel`).
        """
        rng = self._rng
        draws = np.empty((3, DRAW_BLOCK))
        draws[:2] = rng.random((DRAW_BLOCK, 2)).T
        kind = self.params.jitter
        if kind == "uniform":
            draws[2] = math.sqrt(3.0) * (2.0 * rng.random(DRAW_BLOCK) - 1.0)
        elif kind == "normal":
            draws[2] = rng.standard_normal(DRAW_BLOCK)
        else:
            draws[2] = rng.standard_exponential(DRAW_BLOCK) - 1.0
        delays, self._bad = block_delays(draws, self.params, self._bad)
        return delays[::-1].tolist()

    def _arrivals(self, t: float) -> list[Packet]:
        flight, due = self._in_flight, t + ARRIVAL_TOLERANCE_S
        if not flight or flight[0][0] > due:
            return []
        out = []
        while flight and flight[0][0] <= due:
            out.append(heapq.heappop(flight)[2])
        return out

    def next_arrival(self) -> float | None:
        """When the next packet on the wire arrives [s] (None if none is in flight)."""
        return self._in_flight[0][0] if self._in_flight else None


def simulated_link(
    master_to_slave: ChannelParams, slave_to_master: ChannelParams, seed: int = 0
) -> Link:
    """A link of two simulated channels, each with its own generator spawned from ``seed``."""
    rng_ms, rng_sm = (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(2))
    return Link(
        SimulatedChannel(master_to_slave, rng_ms), SimulatedChannel(slave_to_master, rng_sm)
    )
