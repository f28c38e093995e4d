"""Loop pacing to wall-clock time and the loop's period statistics (docs/network.md).

A :class:`RateLimiter` (in the spirit of ``loop-rate-limiters``) keeps a loop at a fixed
period: tick k is due at ``t0 + k T``; the limiter sleeps until shortly before the deadline
and busy-waits the last ``spin_s`` (sleep wakes up late by up to a scheduler slice, a spin
does not). A late loop is not skipped ahead: every tick still runs (the simulated arm
advances by T per tick), so a loop that falls behind catches up by running its next ticks
without sleeping. A tick whose period (time since the previous tick's start) is longer than 1.5 T
(late by more than half a period) counts as a deadline miss; ``late_ticks`` counts the ticks
that started more than half a period behind their schedule (the catch-up after a miss).
"""

from __future__ import annotations

import time

import numpy as np

SPIN_S = 2e-4  # busy-wait before each deadline [s]


class RateLimiter:
    """Paces a loop to a fixed period of wall-clock time.

    Args:
        period_s: The loop period T [s].
        spin_s: How long before a deadline the limiter stops sleeping and spins [s].
        clock: The wall clock [s] (default ``time.perf_counter``).
    """

    def __init__(self, period_s: float, spin_s: float = SPIN_S, clock=time.perf_counter):
        self.period_s, self.spin_s, self.clock = float(period_s), float(spin_s), clock
        self.t0 = clock()
        self.tick = 0
        self.misses = self.late_ticks = 0
        self._starts: list[float] = []
        self._busy: list[float] = []

    def restart(self) -> None:
        """Make now the start of tick 0 (after a wait for the peer)."""
        self.t0, self.tick, self.misses, self.late_ticks = self.clock(), 0, 0, 0
        self._starts, self._busy = [0.0], []

    def now(self) -> float:
        """Wall-clock time since tick 0 [s]."""
        return self.clock() - self.t0

    def sleep(self) -> float:
        """Wait for the next tick's deadline; return the tick's start since tick 0 [s]."""
        if self._starts:
            self._busy.append(self.clock() - self.t0 - self._starts[-1])
        self.tick += 1
        deadline = self.t0 + self.tick * self.period_s
        remaining = deadline - self.clock()
        if remaining > self.spin_s:
            time.sleep(remaining - self.spin_s)
        while self.clock() < deadline:
            pass
        start = self.clock() - self.t0
        if start - self.tick * self.period_s > 0.5 * self.period_s:
            self.late_ticks += 1
        if self._starts and start - self._starts[-1] > 1.5 * self.period_s:
            self.misses += 1
        self._starts.append(start)
        return start

    def stats(self) -> dict:
        """Period statistics so far: median, p99, max [s], deadline misses, late ticks.

        ``*_busy_s``: the time from a tick's start to its call of :meth:`sleep` (the work of
        the tick) [s].
        """
        stats = period_stats(np.asarray(self._starts), self.period_s, self.misses)
        busy = np.asarray(self._busy) if self._busy else np.full(1, np.nan)
        return stats | {
            "late_ticks": self.late_ticks,
            "median_busy_s": float(np.median(busy)),
            "p99_busy_s": float(np.percentile(busy, 99)),
        }


def period_stats(starts: np.ndarray, period_s: float, misses: int) -> dict:
    """The summary's ``loop`` block from the ticks' start times [s]."""
    periods = np.diff(starts)
    if len(periods) == 0:
        periods = np.full(1, np.nan)
    return {
        "period_s": period_s,
        "ticks": int(len(starts)),
        "median_period_s": float(np.median(periods)),
        "p99_period_s": float(np.percentile(periods, 99)),
        "max_period_s": float(np.max(periods)),
        "deadline_misses": int(misses),
    }
