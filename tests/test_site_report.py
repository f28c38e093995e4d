"""What ``teleop site`` prints at the end: the loop's figures, and a warning when it fell behind.

The loop statistics are those of :meth:`teleop.net.pacing.RateLimiter.stats`; the warning
names ``--realtime`` when more than 5 % of the ticks were late (catching up) or missed their
deadline, and is absent otherwise.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from teleop.cli.site_command import _report
from teleop.net.pacing import RateLimiter
from teleop.net.site_loop import SiteRun


class StepClock:
    """A wall clock [s] that advances by the next of ``steps`` at each read."""

    def __init__(self, steps):
        self.t, self.steps = 0.0, iter(steps)

    def __call__(self) -> float:
        self.t += next(self.steps, 1e-6)
        return self.t


def _loop_stats(stall_s: float, ticks: int = 100) -> dict:
    """Stats of a 1 ms loop whose tick 10 takes ``stall_s`` [s] (then it catches up)."""
    steps = [1e-6] * 40 + [stall_s] + [1e-6] * 100_000
    limiter = RateLimiter(1e-3, spin_s=0.0, clock=StepClock(steps))
    limiter.restart()
    for _ in range(ticks - 1):
        limiter.sleep()
    return limiter.stats()


def _printed(capsys, loop: dict) -> tuple[str, str]:
    _report("slave", SiteRun(None, {"loop": loop}, 0, None), Path("s"))
    out = capsys.readouterr()
    return out.out, out.err


@pytest.fixture(autouse=True)
def no_sleep(monkeypatch):
    monkeypatch.setattr("teleop.net.pacing.time.sleep", lambda s: None)


def test_a_loop_on_schedule_prints_its_figures_and_no_warning(capsys):
    loop = _loop_stats(stall_s=1e-6)
    assert loop["late_ticks"] == 0 and loop["deadline_misses"] == 0
    out, err = _printed(capsys, loop)
    assert out.startswith("teleop site slave: 100 ticks, median period 1.000 ms")
    assert "0 deadline misses, 0 late ticks; run in s" in out
    assert err == ""


def test_a_loop_that_fell_behind_warns_with_the_late_share_and_names_realtime(capsys):
    loop = _loop_stats(stall_s=0.05)  # 50 periods behind: the next ~50 ticks catch up
    assert loop["late_ticks"] > 5 and loop["deadline_misses"] == 1
    out, err = _printed(capsys, loop)
    assert f"{loop['late_ticks']} late ticks" in out
    assert err.startswith("teleop site slave: warning: the loop fell behind real time: ")
    assert f"{loop['late_ticks']} of 100 ticks late" in err and "--realtime" in err


def test_the_warning_starts_above_five_percent_of_the_ticks(capsys):
    for late, misses, warned in ((5, 0, False), (6, 0, True), (0, 5, False), (0, 6, True)):
        loop = {"ticks": 100, "median_period_s": 1e-3, "deadline_misses": misses}
        _, err = _printed(capsys, loop | {"late_ticks": late})
        assert ("--realtime" in err) == warned, (late, misses)
