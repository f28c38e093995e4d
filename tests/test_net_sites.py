"""The two sites as two processes over loopback UDP, merged into one run (docs/network.md).

Every process is started on 127.0.0.1 and killed by its PID on the way out; every wait is
bounded. The machine may be busy: deadline misses are reported, not asserted to be zero.
"""

import os
import signal
import time

import numpy as np
import pytest
from net_helpers import (
    CONNECT,
    PRIORITY,
    STEADY,
    SiteProcess,
    free_port,
    site_log,
    site_pair,
    summary,
)

from teleop.cli.main import main
from teleop.configs import PairConfig
from teleop.link.packet import PacketLayout
from teleop.simulation import Scenario
from teleop.simulation.run_log import RunLog

RUN_S = 5.0


def _junk(port: int) -> dict:
    """Send wrong-version, truncated and random datagrams to a site's port; what was sent."""
    import socket

    good = PacketLayout(1, (("x", 3),)).pack(
        PacketLayout(1, (("x", 3),)).compose(0, 0.0, x=[1, 2, 3])
    )
    wrong = good[:4] + bytes([7]) + good[5:]
    rng = np.random.default_rng(5)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        for data in (wrong, wrong, good[:12], good[:20], rng.bytes(64), rng.bytes(300)):
            s.sendto(data, ("127.0.0.1", port))
    return {"wrong_version": 2, "truncated": 2, "garbage": 2}


def _merge(tmp_path, *extra: str) -> int:
    """``teleop merge`` of the two site folders under tmp_path into ``merged``."""
    folders = [str(tmp_path / "master"), str(tmp_path / "slave")]
    return main(["merge", *folders, "--out", str(tmp_path / "merged"), *extra])


def test_two_site_processes_match_the_simulated_run(tmp_path):
    # a stall of a loaded machine below 0.5 s must not fire the watchdog (its hold and re-latch
    # are another run: tested below); here the two processes must give the simulated run
    settle = ["--set", "settling_time_s=4.0", "--watchdog-ms", "500", *STEADY]
    with site_pair(tmp_path, "paper", RUN_S, settle) as (master, slave, port):
        master.wait_for("running")
        sent = _junk(port)
        assert master.finish(RUN_S + 60) == 0, master.stderr
        assert slave.finish(30) == 0, slave.stderr
    assert _merge(tmp_path) == 0
    merged = summary(tmp_path / "merged")
    config = PairConfig.load("paper").with_overrides(duration_s=RUN_S, settling_time_s=4.0)
    ref = Scenario.from_config(config)
    expected = ref.summary(ref.run())["coordination_error_m"]
    got = merged["coordination_error_m"]
    assert abs(got["settled"] - expected["settled"]) < 0.5e-3
    assert abs(got["final"] - expected["final"]) < 0.5e-3
    for site in ("master", "slave"):
        net = merged["net"][site]
        assert net["packets"]["lost"] == 0 and net["packets"]["sent"] > 0.9 * RUN_S * 1000
        assert net["watchdog"]["watchdog_fired"] == 0
        assert net["loop"]["deadline_misses"] >= 0 and net["loop"]["ticks"] == RUN_S * 1000 + 1
    # counted and ignored, the run went on (rejected lists every reason: the others are 0)
    rejected = merged["net"]["slave"]["rejected"]
    assert {reason: n for reason, n in rejected.items() if n} == sent
    log = RunLog.read(tmp_path / "merged")  # a normal run folder: log, layout and plots
    assert (tmp_path / "merged" / "plots").is_dir()
    # its rows are the master's ticks over the time the slave's log covers on the master's
    # clock: every one of them, in order (how many is the sites' start and end offset, which
    # a loaded machine stretches: the master starts after the slave's first packet and each
    # site ends as late as its last catch-up)
    mwall = site_log(tmp_path / "master").column("t_wall")
    span = site_log(tmp_path / "slave").column("t_wall")[[0, -1]] - merged["net"]["clock_offset_s"]
    covered = (mwall >= span[0]) & (mwall <= span[1])
    t = log.view().column("t")
    assert log.rows == np.count_nonzero(covered) > 0 and np.allclose(np.diff(t), 1e-3)
    page = tmp_path / "replay.html"
    assert main(["replay", str(tmp_path / "merged"), "--html", str(page)]) == 0
    assert page.stat().st_size > 0


FAST_PATH = (
    "operator.waypoints=[[0.0, 'start'], [0.5, 'start'], [3.0, 0.02, -0.19], "
    "[4.0, 0.02, -0.215], [7.0, 0.02, -0.215]]"
)


@pytest.mark.parametrize("passivity", ["tdpa", "tank"])
def test_a_delayed_lossy_real_link_stays_passive_with_wall_contact(tmp_path, passivity):
    duration = 7.0
    extra = [
        "--set",
        FAST_PATH,
        "--set",
        "settling_time_s=5.0",
        "--delay-ms",
        "25",
        "--loss",
        "0.05",
        "--passivity",
        passivity,
        "--seed",
        "3",
        "--watchdog-ms",
        "500",  # a stall of a loaded machine must not turn the run into a hold and re-latch
        *STEADY,
    ]
    with site_pair(tmp_path, "paper", duration, extra) as (master, slave, _):
        assert master.finish(duration + 90) == 0, master.stderr
        assert slave.finish(30) == 0, slave.stderr
    assert _merge(tmp_path, "--no-plots") == 0
    s = summary(tmp_path / "merged")
    assert s["diverged"] is None
    assert s["coordination_error_m"]["max"] < 0.2  # bounded: the start error is 0.107 m
    assert s["wall_contact_s"] > 2.0
    lost = s["net"]["slave"]["packets"]["impairment_lost"]
    assert 0.02 * duration * 1000 < lost < 0.08 * duration * 1000  # 5 % of ~7000 packets
    if passivity == "tdpa":
        # the merge puts the slave's port energy on the master's clock to within about a
        # tick: port power (< 0.05 W here) x 2 ms is the tolerance of W_link >= 0
        assert s["link"]["W_link_J"]["min"] >= -1e-4 and s["link"]["E_pc_J"] > 0
    else:  # tanks: the levels are the books (the port energies may go negative)
        assert s["link"]["H_J"]["min"] >= 0.0


def test_the_sites_send_at_the_tables_packet_rate_and_apply_its_burst_loss(tmp_path):
    duration, rate = 2.0, 250.0  # [s], [Hz]
    extra = ["--set", f"link.rate_hz={rate}", "--set", "link.burst_loss={enter=0.05,leave=0.5}"]
    with site_pair(tmp_path, "paper", duration, extra) as (master, slave, _):
        assert master.finish(duration + 90) == 0, master.stderr
        assert slave.finish(30) == 0, slave.stderr
    for site in ("master", "slave"):
        s = summary(tmp_path / site)
        assert s["net"]["rate_hz"] == rate
        assert s["net"]["burst_loss"] == {"enter": 0.05, "leave": 0.5}
        packets = s["packets"]
        # one packet per period 1 / rate of tick time, ticks k T for k = 0 .. duration / T: the
        # slots 0 .. rate x duration (501, not one a tick: 2001); the master's hellos, sent
        # while it waits for the slave (more on a slow start), come on top of them
        hellos = packets["hellos"]
        assert packets["sent"] - hellos == rate * duration + 1
        assert (hellos >= 1) if site == "master" else (hellos == 0)  # the slave only answers
        assert packets["wire_lost"] <= 2  # loopback: a packet skipped by the rate is no loss
        # bursts of 2 packets on average, 9 % of them (enter / (enter + leave)) on average
        assert 0.02 * rate * duration < packets["impairment_lost"] < 0.2 * rate * duration
    assert _merge(tmp_path, "--no-plots") == 0
    link = summary(tmp_path / "merged")["link"]
    assert link["burst_loss"] == {"enter": 0.05, "leave": 0.5} and link.get("rate_hz", rate) == rate


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["site", "master", "paper"], "--peer"),
        (["site", "master", "paper", "--peer", "localhost"], "HOST:PORT"),
        (["site", "slave", "paper"], "--listen"),
        (["site", "slave", "paper", "--listen", "0", "--delay-ms", "1", "2", "3"], "--delay-ms"),
        (["site", "slave", "paper", "--listen", "0", "--watchdog-ms", "0"], "--watchdog-ms"),
        (["site", "slave", "paper", "--listen", "70000"], "--listen 70000: not a UDP port"),
        (["site", "slave", "paper", "--listen", "-1"], "--listen -1: not a UDP port"),
        (["site", "slave", "paper", "--listen", "0", "--seed", "-1"], "--seed -1: must be >= 0"),
        (["site", "slave", "paper", "--listen", "0", "--delay-ms", "-5"], "--delay-ms -5: must"),
        (["site", "slave", "paper", "--listen", "0", "--delay-ms", "5", "-1"], "--delay-ms 5 -1"),
        (["site", "slave", "paper", "--listen", "0", "--jitter-ms", "nan"], "--jitter-ms nan"),
        (["site", "slave", "paper", "--listen", "0", "--loss", "1.5"], "--loss 1.5: must be <"),
    ],
)
def test_bad_site_flags_are_one_line_and_exit_2(argv, needle, capsys, tmp_path):
    assert main([*argv, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and not (tmp_path / "x").exists()


def test_a_master_started_before_its_slave_waits_for_it(tmp_path):
    port = free_port()
    common = ["--duration", "2", *PRIORITY, *CONNECT]  # the master waits for its slave's start
    master = SiteProcess(
        [
            "master",
            "paper",
            "--peer",
            f"127.0.0.1:{port}",
            "--out",
            str(tmp_path / "master"),
            *common,
        ],
        tmp_path,
    )
    slave = None
    try:
        master.wait_for("waiting for the peer")
        time.sleep(1.0)  # hellos go to a closed port meanwhile
        assert master.proc.poll() is None
        slave = SiteProcess(
            ["slave", "paper", "--listen", str(port), "--out", str(tmp_path / "slave"), *common],
            tmp_path,
        )
        assert master.finish(90) == 0, master.stderr
        assert slave.finish(30) == 0, slave.stderr
    finally:
        for p in (master, slave):
            if p is not None:
                p.kill()
    s = summary(tmp_path / "master")
    assert s["loop"]["ticks"] == 2001 and s["watchdog"]["ticks"]["connecting"] == 0


def test_a_link_flag_refuses_what_the_link_table_refuses(capsys, tmp_path):
    argv = ["site", "slave", "paper", "--listen", "0", "--out", str(tmp_path / "x")]
    assert main([*argv, "--set", "link.seed=-1"]) == 2
    assert "link.seed must be >= 0" in capsys.readouterr().err
    assert main([*argv, "--seed", "-1"]) == 2
    assert "--seed -1: must be >= 0" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_a_site_interrupted_while_waiting_for_its_peer_exits_130_with_one_line(tmp_path):
    args = ["slave", "paper", "--listen", "0", "--connect-timeout", "60"]
    site = SiteProcess([*args, "--out", str(tmp_path / "x")], tmp_path)
    try:
        site.wait_for("waiting for the peer")
        time.sleep(1.0)  # inside the wait for the peer (its stop request is installed)
        os.kill(site.pid, signal.SIGINT)
        status = site.finish(30.0)
    finally:
        site.kill()
    err = site.stderr.strip().splitlines()
    assert status == 130, site.stderr
    assert err == ["teleop site slave: interrupted while waiting for the peer; nothing was run"]
    assert not (tmp_path / "x").exists()


def test_a_mujoco_slave_site_logs_its_objects_and_the_merged_run_replays_them(tmp_path):
    import umsgpack

    from teleop.viz.replay import load_run, scene_for, show_row
    from teleop.viz.scene import static_viewer

    duration = 1.0  # the box rests on the table: the hand holds its start for 1 s
    with site_pair(tmp_path, "panda_box", duration, ["--watchdog-ms", "500"]) as (master, slave, _):
        assert master.finish(duration + 90) == 0, master.stderr
        assert slave.finish(30) == 0, slave.stderr
    pose = site_log(tmp_path / "slave").block("pose_box")
    assert np.allclose(pose[0], [0.39, 0.0, 0.45, 1.0, 0.0, 0.0, 0.0])  # as configured
    assert np.all(np.abs(pose[:, 2] - 0.45) < 1e-3)  # on the table top (z = 0.42 m)
    assert _merge(tmp_path, "--no-plots") == 0
    scenario, log = load_run(tmp_path / "merged")
    merged = log.view().block("pose_box")
    assert np.allclose(np.linalg.norm(merged[:, 3:], axis=1), 1.0)
    assert np.all(np.abs(merged[:, 2] - 0.45) < 1e-3)
    scene = scene_for(scenario, viewer=static_viewer())
    show_row(scene, log, log.rows - 1)  # as teleop replay draws a frame
    sent = [umsgpack.unpackb(c) for c in scene.viewer.window.commands()]
    box = [d for d in sent if d["type"] == "set_transform" and d["path"] == "/meshcat/objects/box"]
    moved = np.array(box[-1]["matrix"], dtype=float).reshape(4, 4).T  # column-major
    assert np.allclose(moved[:3, 3], merged[-1, :3])
