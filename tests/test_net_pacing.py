"""RateLimiter (docs/network.md, section 3): deadlines, misses, catch-up, period statistics."""

import numpy as np

from teleop.net.pacing import RateLimiter, period_stats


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
    starts = np.array([limiter.sleep() for _ in range(200)])
    # What holds at any load: no tick starts before its deadline k T, so 200 ticks take at
    # least 200 T (on average no faster than 1 kHz). A stall of S is followed by about S / T
    # ticks started back to back (the catch-up), so the median period is not bounded under
    # load; the fake-clock tests above check the periods exactly.
    assert np.all(starts >= 1e-3 * np.arange(1, 201))
    assert np.all(np.diff(starts) >= 0)
    assert starts[-1] >= 0.2 and limiter.now() >= starts[-1]
    assert limiter.stats()["ticks"] == 201


def test_period_statistics_are_the_median_p99_and_max_of_the_differences():
    starts = np.cumsum(np.r_[0.0, np.full(98, 1e-3), 3e-3])
    s = period_stats(starts, 1e-3, 1)
    assert abs(s["median_period_s"] - 1e-3) < 1e-12 and abs(s["max_period_s"] - 3e-3) < 1e-12
    assert abs(s["p99_period_s"] - np.percentile(np.diff(starts), 99)) < 1e-15
