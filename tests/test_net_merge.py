"""teleop merge: the slave's rows put on the master's clock (docs/network.md, section 5)."""

import json

import numpy as np
import pytest

from teleop.cli.main import main
from teleop.configs import PairConfig
from teleop.net.merge import clock_offset, merge_logs
from teleop.net.site_log import master_layout, slave_layout
from teleop.simulation import Scenario
from teleop.simulation.run_log import LogView


def test_the_clock_offset_is_half_the_difference_of_the_one_way_minima():
    theta, delay = 0.0123, 0.0004  # slave clock ahead by 12.3 ms, 0.4 ms each way
    master = {"one_way_min_s": -theta + delay}
    slave = {"one_way_min_s": theta + delay}
    assert clock_offset(master, slave) == pytest.approx(theta, abs=1e-15)
    assert clock_offset({"one_way_min_s": None}, slave) == 0.0


def _view(layout, t, fill):
    data = np.zeros((len(t), layout.width))
    view = LogView(layout, data)
    for name, values in fill.items():
        data[:, layout.slice(name)] = np.reshape(values, (len(t), -1))
    return view


def test_merged_slave_rows_are_the_slave_at_the_masters_instants():
    scenario = Scenario.from_config(PairConfig.load("paper"))
    theta, dt = 0.0037, 1e-3
    k = np.arange(2000)
    tm, ts = k * dt, k * dt  # each site's own tick clock

    def x2_true(t):  # the slave's path in master time
        return np.column_stack((0.1 * np.sin(3 * t), 0.05 * np.cos(2 * t)))

    master = _view(
        master_layout(2, 2, 2),
        tm,
        {"t": tm, "x1": x2_true(tm) + 0.01, "W_port": -tm, "E_pc": 0 * tm},
    )
    slave_time = ts - theta  # a slave row stamped ts happened at master time ts - theta
    slave = _view(
        slave_layout(3, 2, 2),
        ts,
        {
            "t": ts,
            "x2": x2_true(slave_time),
            "W_port": slave_time + 0.5,
            "x1_rx": x2_true(slave_time) + 0.01,
            "xE_delayed": 0 * x2_true(ts) + 0.01,
        },
    )
    log = merge_logs(scenario, master, slave, theta).view()
    t = log.column("t")
    assert t[0] >= slave_time[0] and t[-1] <= slave_time[-1] and log.rows >= len(k) - 5
    # linear interpolation of a smooth path: error <= dt^2 / 8 max|x''| = 1.2e-7 m
    assert np.max(np.abs(log.block("x2") - x2_true(t))) < 2e-7
    assert np.max(np.abs(log.column("W_link") - 0.5)) < 1e-12  # -t + (t + 0.5): aligned
    # xE = xE_delayed + (x1(t) - x1_rx): the mapped master now minus the slave now
    assert np.max(np.abs(log.block("xE") - 0.01)) < 2e-7


def test_merge_refuses_folders_of_the_wrong_site_in_one_line(tmp_path, capsys):
    for name, site in (("a", "slave"), ("b", "master")):
        (tmp_path / name).mkdir()
        (tmp_path / name / "summary.json").write_text(json.dumps({"site": site}))
    assert (
        main(["merge", str(tmp_path / "a"), str(tmp_path / "b"), "--out", str(tmp_path / "m")]) == 2
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "MASTER_DIR then SLAVE_DIR" in err[0]
    assert (
        main(["merge", str(tmp_path / "nope"), str(tmp_path / "b"), "--out", str(tmp_path / "m")])
        == 2
    )
    assert "missing or damaged" in capsys.readouterr().err and not (tmp_path / "m").exists()
