"""RateLimiter and Watchdog (docs/network.md): deadlines, misses, states, the feedback gain."""

import numpy as np

from teleop.net.pacing import RateLimiter, period_stats
from teleop.net.watchdog import CONNECTING, DEGRADED, LOST, UP, Watchdog, WatchdogParams


class FakeClock:
    """A clock that advances only when told (sleep is replaced by spinning on it)."""

    def __init__(self):
        self.t = 0.0
        self.step = 1e-5

    def __call__(self):
        self.t += self.step
        return self.t


def test_the_limiter_holds_each_tick_to_its_deadline():
    clock = FakeClock()
    limiter = RateLimiter(1e-3, spin_s=1.0, clock=clock)  # spin only: no real sleep
    limiter.restart()
    starts = [limiter.sleep() for _ in range(50)]
    deadlines = 1e-3 * np.arange(1, 51)
    assert np.all(np.array(starts) >= deadlines)
    assert np.all(np.array(starts) - deadlines < 2 * clock.step)
    assert limiter.misses == 0 and limiter.late_ticks == 0


def test_a_stalled_tick_is_a_miss_and_the_loop_catches_up_without_skipping():
    clock = FakeClock()
    limiter = RateLimiter(1e-3, spin_s=1.0, clock=clock)
    limiter.restart()
    for _ in range(5):
        limiter.sleep()
    clock.t += 4.2e-3  # the work of tick 5 took 4.2 ms
    starts = [limiter.sleep() for _ in range(10)]
    assert limiter.misses == 1  # one period of 4.2 ms > 1.5 T
    assert limiter.late_ticks == 3  # ticks 6-8 start behind schedule (9.2 ms), 9 is back on it
    assert limiter.tick == 15 and abs(starts[-1] - 15e-3) < 2 * clock.step
    stats = limiter.stats()
    assert stats["deadline_misses"] == 1 and stats["max_period_s"] > 4e-3


def test_the_real_limiter_keeps_a_1_khz_loop_on_average():
    limiter = RateLimiter(1e-3)
    limiter.restart()
    for _ in range(200):
        limiter.sleep()
    stats = limiter.stats()
    # ticks never start early; the median period is the period whatever the load
    assert limiter.now() >= 0.2
    assert abs(stats["median_period_s"] - 1e-3) < 0.5e-3
    assert stats["ticks"] == 201


def test_period_statistics_are_the_median_p99_and_max_of_the_differences():
    starts = np.cumsum(np.r_[0.0, np.full(98, 1e-3), 3e-3])
    s = period_stats(starts, 1e-3, 1)
    assert abs(s["median_period_s"] - 1e-3) < 1e-12 and abs(s["max_period_s"] - 3e-3) < 1e-12
    assert abs(s["p99_period_s"] - np.percentile(np.diff(starts), 99)) < 1e-15


def test_the_watchdog_walks_through_its_states_and_fires_once_per_loss():
    w = Watchdog(WatchdogParams(watchdog_s=0.05, degraded_s=0.01, fade_s=0.02))
    assert w.update(0.0, None) == CONNECTING
    assert w.update(0.005, 0.0) == UP
    assert w.update(0.03, 0.0) == DEGRADED
    assert w.update(0.0501, 0.0) == LOST and w.fired == 1
    assert w.update(0.06, 0.0) == LOST and w.fired == 1
    assert w.update(0.07, 0.07) == UP
    assert w.update(0.2, 0.07) == LOST and w.fired == 2
    assert abs(w.first_fire_s - 0.0501) < 1e-12


def test_the_feedback_gain_fades_to_zero_within_the_fade_time_and_back():
    p = WatchdogParams(watchdog_s=0.05, fade_s=0.02)
    w = Watchdog(p)
    t = np.arange(0.0, 0.2, 1e-3)
    gains = []
    for now in t:
        last = now if now < 0.05 else 0.05  # packets every tick until 0.05 s
        if now >= 0.16:
            last = now  # back at 0.16 s
        w.update(now, last)
        gains.append(w.gain)
    gains = np.array(gains)
    fire = 0.05 + p.watchdog_s
    assert np.all(gains[t <= fire] == 1.0)
    assert np.all(gains[(t >= fire + p.fade_s + 1e-3) & (t < 0.16)] == 0.0)
    assert np.all(np.diff(gains) >= -1e-3 / p.fade_s - 1e-12)  # linear, no jump
    assert gains[-1] == 1.0 and np.all(gains[(t > 0.16) & (t < 0.16 + p.fade_s - 2e-3)] < 1.0)


def test_a_peer_lost_for_the_peer_timeout_is_gone():
    w = Watchdog(WatchdogParams(watchdog_s=0.05, peer_timeout_s=1.0))
    w.update(0.0, 0.0)
    w.update(0.06, 0.0)
    assert not w.gone(1.0)
    assert w.gone(1.07)
