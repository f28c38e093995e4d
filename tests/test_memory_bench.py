"""The memory benchmark: real ``teleop run`` processes, their peak RSS, the ratio."""

from __future__ import annotations

import pytest

from teleop.benchmark.memory_bench import memory_figures, memory_table
from teleop.errors import TeleopError


def test_memory_figures_of_two_short_runs_are_real_peaks():
    figures = memory_figures("paper", (0.2, 0.4))
    short, long = figures["runs"]
    assert [short["duration_s"], long["duration_s"]] == [0.2, 0.4]
    assert 50 < short["peak_rss_mb"] < 4000  # [MB]: python, numpy, pinocchio, numba loaded
    assert figures["ratio"] == pytest.approx(long["peak_rss_mb"] / short["peak_rss_mb"])
    assert "ratio long / short" in memory_table(figures)


def test_a_failing_run_is_reported_in_one_line():
    with pytest.raises(TeleopError, match="no_such_config.*failed") as error:
        memory_figures("no_such_config", (0.1, 0.2))
    assert "\n" not in str(error.value)
