"""The sweep's progress line: points done, failed and diverged counted apart."""

from teleop.sweep.progress import SweepProgress


def test_a_diverged_point_is_counted_as_diverged_not_failed():
    bar = SweepProgress(4, enabled=False)
    bar.update(False)
    bar.update(False, diverged=True)
    bar.update(True)
    assert (bar.done, bar.failed, bar.diverged) == (3, 1, 1)
    assert bar.line().startswith("sweep: 3/4 done, 1 failed, 1 diverged, 1 left, ETA ")
