"""teleop merge: the slave's rows put on the master's wall clock (docs/network.md, section 5)."""

import json

import numpy as np

from teleop.cli.main import main
from teleop.configs import PairConfig
from teleop.net.merge import clock_offset, merge_logs
from teleop.net.site_log import master_layout, slave_layout
from teleop.simulation import Scenario
from teleop.simulation.run_log import LogView

DT = 1e-3


def _view(layout, rows, fill):
    data = np.zeros((rows, layout.width))
    for name, values in fill.items():
        data[:, layout.slice(name)] = np.reshape(values, (rows, -1))
    return LogView(layout, data)


def _x2_true(t):
    """The slave's path in master wall time [m]."""
    return np.column_stack((0.1 * np.sin(3 * t), 0.05 * np.cos(2 * t)))


def test_merged_slave_rows_are_the_slave_at_the_masters_instants():
    scenario = Scenario.from_config(PairConfig.load("paper"))
    theta = 0.0037  # the slave's wall clock is 3.7 ms ahead of the master's
    k = np.arange(2000)
    t = k * DT  # each site's own tick clock; both on schedule (t_wall = t)
    master = _view(
        master_layout(2, 2, 2),
        len(k),
        {"t": t, "t_wall": t, "x1": _x2_true(t) + 0.01, "W_port": -t},
    )
    at = t - theta  # a slave row at its wall time w happened at master wall time w - theta
    slave = _view(
        slave_layout(3, 2, 2),
        len(k),
        {
            "t": t,
            "t_wall": t,
            "x2": _x2_true(at),
            "W_port": at + 0.5,
            "x1_rx": _x2_true(at) + 0.01,
            "xE_delayed": 0 * _x2_true(at) + 0.01,
        },
    )
    log = merge_logs(scenario, master, slave, theta).view()
    tm = log.column("t")
    assert tm[0] >= at[0] and tm[-1] <= at[-1] and log.rows >= len(k) - 5
    # linear interpolation of a smooth path: error <= dt^2 / 8 max|x''| = 1.2e-7 m
    assert np.max(np.abs(log.block("x2") - _x2_true(tm))) < 2e-7
    assert np.max(np.abs(log.column("W_link") - 0.5)) < 1e-12  # -t + (t + 0.5): aligned
    # xE = xE_delayed + (x1(t) - x1_rx): the mapped master now minus the slave now
    assert np.max(np.abs(log.block("xE") - 0.01)) < 2e-7


def _exchange(theta, delta, lag_m):
    """Both sites' logs of a packet exchange; the master's ticks late by lag_m(t) [s]."""
    k = np.arange(3000)
    t = k * DT
    wall_m = t + lag_m(t)  # when the master's tick k ran (and sent), master wall clock
    # the newest packet at a row: the sender's newest tick that has arrived by then
    j = np.searchsorted(wall_m + theta + delta, t, side="right") - 1  # at the slave (wall t)
    i = np.searchsorted(t - theta + delta, wall_m, side="right") - 1  # at the master
    master = _view(
        master_layout(2, 2, 2),
        len(k),
        {"t": t, "t_wall": wall_m, "rx_stamp": np.where(i >= 0, i * DT, np.nan)},
    )
    slave = _view(
        slave_layout(3, 2, 2),
        len(k),
        {"t": t, "t_wall": t, "rx_stamp": np.where(j >= 0, j * DT, -1.0)},
    )
    return master, slave


def test_the_clock_offset_comes_from_the_packets_stamps_to_half_a_tick():
    theta, delta = 0.0037, 0.00025
    master, slave = _exchange(theta, delta, lambda t: 0 * t)
    assert abs(clock_offset(master, slave, DT) - theta) <= DT / 2
    # a master whose ticks fall 20 ms behind its wall clock for 0.5 s: the stamps show it
    master, slave = _exchange(theta, delta, lambda t: np.where((t > 1) & (t < 1.5), 0.02, 0.0))
    assert abs(clock_offset(master, slave, DT) - theta) <= DT / 2


def test_merge_refuses_folders_of_the_wrong_site_in_one_line(tmp_path, capsys):
    for name, site in (("a", "slave"), ("b", "master")):
        (tmp_path / name).mkdir()
        (tmp_path / name / "summary.json").write_text(json.dumps({"site": site}))
    out = str(tmp_path / "m")
    assert main(["merge", str(tmp_path / "a"), str(tmp_path / "b"), "--out", out]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "MASTER_DIR then SLAVE_DIR" in err[0]
    assert main(["merge", str(tmp_path / "nope"), str(tmp_path / "b"), "--out", out]) == 2
    assert "missing or damaged" in capsys.readouterr().err and not (tmp_path / "m").exists()


def test_merge_never_writes_over_one_of_the_site_folders_it_reads(tmp_path, capsys):
    from teleop.configs import PairConfig

    for name, site in (("a", "master"), ("b", "slave")):
        (tmp_path / name).mkdir()
        (tmp_path / name / "summary.json").write_text(json.dumps({"site": site}))
        (tmp_path / name / "config.toml").write_text(PairConfig.load("paper").to_toml())
    before = sorted(p.name for p in (tmp_path / "a").iterdir())
    for out in ("a", "b"):
        args = [str(tmp_path / "a"), str(tmp_path / "b"), "--out", str(tmp_path / out)]
        assert main(["merge", *args, "--force"]) == 2
        assert "is one of the site folders it merges" in capsys.readouterr().err
    assert sorted(p.name for p in (tmp_path / "a").iterdir()) == before


def _box_path(t):
    """A loose box's logged pose along the slave's wall time: a slide and a yaw (7 entries)."""
    half = 0.5 * t  # half the yaw angle [rad]
    return np.column_stack((0.39 + 0.1 * t, 0 * t, 0.45 + 0 * t, np.cos(half), 0 * t, 0 * t,
                            np.sin(half)))  # fmt: skip


def test_the_merged_run_carries_the_slaves_object_poses_as_teleop_run_logs_them():
    scenario = Scenario.from_config(PairConfig.load("panda_box"))
    m, s = scenario.master, scenario.slave
    k = np.arange(1000)
    t, theta = k * DT, 0.0037
    master = _view(master_layout(m.nv, 3, 3), len(k), {"t": t, "t_wall": t})
    fill = {"t": t, "t_wall": t, "pose_box": _box_path(t)}
    slave = _view(slave_layout(s.nv, 3, 3, ("box",)), len(k), fill)
    log = merge_logs(scenario, master, slave, theta).view()
    poses = [g for g in log.layout.groups if g.name.startswith("pose_")]
    run = [g for g in scenario.simulator.log_layout().groups if g.name.startswith("pose_")]
    assert poses == run and log.layout.groups[-1] == run[-1]  # teleop run's columns, last
    # the slave's row at master wall time w is its row at w + theta; the slide is linear
    tm = log.column("t")
    assert np.max(np.abs(log.block("pose_box")[:, :3] - _box_path(tm + theta)[:, :3])) < 1e-12
    q = log.block("pose_box")[:, 3:]  # a chord of a 1 ms yaw: |q| within (0.5e-3)^2 of 1
    assert np.max(np.abs(np.linalg.norm(q, axis=1) - 1.0)) < 1e-6
    # a slave folder written before the slave site logged its objects merges without them
    old = _view(slave_layout(s.nv, 3, 3), len(k), {"t": t, "t_wall": t})
    plain = merge_logs(scenario, master, old, theta).view()
    assert not [g for g in plain.layout.groups if g.name.startswith("pose_")]
    assert plain.layout.width == log.layout.width - 7
