"""The link's state at a site, and the watchdog's feedback gain (docs/network.md).

From the age of the newest packet delivered to the site (wall-clock time since it was
received):

- ``connecting``: no packet yet;
- ``up``: age <= ``degraded_s`` (default 10 ms);
- ``degraded``: ``degraded_s`` < age <= ``watchdog_s`` (default 50 ms): the newest packet is
  still used;
- ``lost``: age > ``watchdog_s``: the watchdog has fired. The slave site holds its arm (the
  clutch hold); the master site fades its feedback force to zero over ``fade_s`` (default
  20 ms), so it is zero at most ``watchdog_s + fade_s`` after the last packet. When packets
  come back the gain rises back to 1 over ``fade_s`` and the slave re-latches its mapping.

A site whose link has been ``lost`` for ``peer_timeout_s`` in one stretch has lost its peer
for good: it stops (:attr:`Watchdog.gone`).
"""

from __future__ import annotations

from dataclasses import dataclass

CONNECTING, UP, DEGRADED, LOST = 0, 1, 2, 3
STATES = ("connecting", "up", "degraded", "lost")


@dataclass(frozen=True)
class WatchdogParams:
    """Watchdog thresholds [s]."""

    watchdog_s: float = 0.05
    degraded_s: float = 0.01
    fade_s: float = 0.02
    peer_timeout_s: float = 2.0
    connect_timeout_s: float = 10.0


class Watchdog:
    """Tracks the link's state from delivery times and the master's feedback gain.

    Args:
        params: The thresholds.
    """

    def __init__(self, params: WatchdogParams | None = None):
        self.params = params or WatchdogParams()
        self.state = CONNECTING
        self.gain = 1.0
        self.fired = 0
        self.first_fire_s: float | None = None
        self.counts = [0, 0, 0, 0]
        self._lost_since: float | None = None
        self._last_update: float | None = None

    def update(self, now: float, last_delivery: float | None) -> int:
        """The state at wall-clock time ``now`` [s] (``last_delivery``: same clock, or None)."""
        p = self.params
        if last_delivery is None:
            state = CONNECTING
        else:
            age = now - last_delivery
            state = UP if age <= p.degraded_s else DEGRADED if age <= p.watchdog_s else LOST
        if state == LOST and self.state != LOST:
            self.fired += 1
            self._lost_since = now
            if self.first_fire_s is None:
                self.first_fire_s = now
        elif state != LOST:
            self._lost_since = None
        self._step_gain(now, 0.0 if state == LOST else 1.0)
        self.state = state
        self.counts[state] += 1
        return state

    def _step_gain(self, now: float, target: float) -> None:
        """Move the gain linearly towards ``target`` by (time since last update) / fade_s."""
        dt = 0.0 if self._last_update is None else now - self._last_update
        self._last_update = now
        step = dt / self.params.fade_s if self.params.fade_s > 0 else 1.0
        self.gain = (
            min(self.gain + step, target) if target > self.gain else max(self.gain - step, target)
        )

    def gone(self, now: float) -> bool:
        """The link has been lost for ``peer_timeout_s`` in one stretch."""
        return self._lost_since is not None and now - self._lost_since > self.params.peer_timeout_s

    def summary(self) -> dict:
        """Ticks per state, how often the watchdog fired and when first [s]."""
        return {
            "ticks": dict(zip(STATES, self.counts, strict=True)),
            "watchdog_fired": self.fired,
            "first_fire_s": self.first_fire_s,
            "watchdog_ms": 1e3 * self.params.watchdog_s,
            "fade_ms": 1e3 * self.params.fade_s,
        }
