"""The results table: figures from a summary, the status of a point, axis cells."""

import math

from teleop.sweep.results import NUMBERS, axis_value, figures, status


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


def test_axis_cells_show_equal_lists_as_their_number_and_others_as_json():
    assert axis_value([150.0, 150.0]) == 150.0
    assert axis_value([7.5, 5.0]) == "[7.5, 5.0]"
    assert axis_value("tank") == "tank" and axis_value(10) == 10
