"""The results table: figures from a summary, the status of a point, axis cells."""

import math

import pyarrow.parquet as pq

from teleop.sweep.plan import Point
from teleop.sweep.results import NUMBERS, axis_cells, column_cells, figures, status, write_table


def _summary(**changes):
    summary = {
        "coordination_error_m": {"max": 0.1, "rms": 0.05, "final": 1e-3, "settled": None},
        "events": {"saturated_ticks": 0, "joint_limit_excess_rad": 0.0},
        "diverged": None,
        "duration_s": 2.0,
        "max_abs_tau1_Nm": 0.5,
        "max_abs_tau2_Nm": 0.7,
        "wall_contact_s": 0.3,
        "max_wall_force_N": 0.2,
        "energy": {"balance_residual_rel": 1e-5, "total_abs_work_J": 0.02},
        "wall_clock_s": 0.4,
    }
    return summary | changes


def _link(W_min, H=None):
    return {"W_link_J": {"min": W_min, "final": 0.0}, "E_pc_J": 0.01, "H_J": H}


def test_figures_hold_every_numeric_column_and_nan_where_a_run_has_no_such_figure():
    row = figures(_summary())
    assert set(NUMBERS) <= set(row)
    assert math.isnan(row["W_link_min_J"]) and math.isnan(row["coordination_error_settled_m"])
    linked = figures(_summary(link=_link(-0.5)))
    assert linked["W_link_min_J"] == -0.5 and linked["E_pc_J"] == 0.01


def test_status_separates_stable_unstable_diverged_and_failed():
    assert status(figures(_summary())) == "stable"
    assert status(figures(_summary(link=_link(-1e-5)))) == "stable"  # 0.05 % of the work
    assert status(figures(_summary(link=_link(-1e-3)))) == "unstable"  # 5 %: the link generates
    tank_ok = _summary(link=_link(-1e-3, {"min": 0.2, "final": 0.3}))
    assert status(figures(tank_ok)) == "stable"  # a tank's books, not W_link, bound it
    tank_empty = _summary(link=_link(0.0, {"min": -0.1, "final": 0.3}))
    assert status(figures(tank_empty)) == "unstable"
    saturated = _summary(events={"saturated_ticks": 3, "joint_limit_excess_rad": 0.0})
    assert status(figures(saturated)) == "unstable"
    diverged = figures(_summary(diverged={"time_s": 1.2, "cause": "energy above 1 J"}))
    assert status(diverged) == "diverged" and diverged["cause"] == "energy above 1 J"
    assert status(figures(_summary()) | {"failed": True}) == "failed"


def test_an_axis_of_numbers_or_equal_entry_lists_is_a_column_of_numbers():
    assert column_cells([[150.0, 150.0], [15, 15]]) == [150.0, 15.0]
    assert column_cells([0, 10, 25.5]) == [0, 10, 25.5]
    assert column_cells(["none", "tank"]) == ["none", "tank"]
    assert column_cells([True, False]) == [True, False]


def test_an_axis_that_mixes_equal_and_unequal_lists_is_json_text_for_every_value():
    assert column_cells([[15.0, 15.0], [15.0, 150.0]]) == ["[15.0, 15.0]", "[15.0, 150.0]"]
    assert column_cells([[7.5, 5.0]]) == ["[7.5, 5.0]"]
    assert column_cells([True, 1.0]) == ["true", "1.0"]  # one type per column
    assert column_cells([[{"type": "joint_limits"}], [[1, 1]]])[1] == "[[1, 1]]"


def test_a_table_with_a_mixed_list_axis_is_written_with_one_type_per_column(tmp_path):
    values = [[15.0, 15.0], [15.0, 150.0], [150.0, 150.0]]
    points = [
        Point(i, f"{i:04d}-0", {"walls.0.stiffness": v, "link.delay_ms": d}, None)
        for i, (v, d) in enumerate(zip(values, [0, 10, 25.0], strict=True))
    ]
    cells = axis_cells(points)
    write_table([{"point": p.id} | cells[p.id] for p in points], tmp_path)  # ArrowInvalid before
    table = pq.read_table(tmp_path / "results.parquet")
    assert table.column("walls.0.stiffness").to_pylist() == [
        "[15.0, 15.0]",
        "[15.0, 150.0]",
        "[150.0, 150.0]",
    ]
    assert table.column("link.delay_ms").to_pylist() == [0.0, 10.0, 25.0]
    assert (tmp_path / "results.csv").read_text().count("\n") == 4
