"""The MuJoCo bench's figures: medians, ratios and real-time factors of tick durations."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.plants.mujoco_bench import figures, mujoco_table


def test_tick_figures_are_the_median_its_ratio_and_the_real_time_factor():
    seconds = np.array([100e-6] * 98 + [900e-6, 1000e-6])  # two slow ticks
    row = figures(seconds, baseline_us=50.0, control_dt=1e-3)
    assert row["tick_us"]["median"] == pytest.approx(100.0)
    assert row["tick_us"]["p99"] > 900.0
    assert row["ratio"] == pytest.approx(2.0)
    assert row["real_time_factor"] == pytest.approx(10.0)  # 1 ms of control per 100 us tick
    assert row["ticks"] == 100


def test_table_has_one_line_per_run_and_plant():
    row = figures(np.full(10, 200e-6), 100.0, 1e-3)
    text = mujoco_table({"paper": {"pinocchio": row, "mujoco": row}, "box": {"mujoco": row}})
    lines = text.splitlines()
    assert len(lines) == 2 + 3
    assert "paper" in lines[2] and "5.00" in lines[2] and "2.00" in lines[2]
