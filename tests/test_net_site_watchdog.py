"""A site's watchdog over loopback UDP: a killed, stopped or absent peer (docs/network.md §4).

Every process is started on 127.0.0.1 and killed by its PID on the way out; every wait is
bounded.
"""

import os
import signal
import time

import numpy as np
from net_helpers import fire_after, fires, first_index, site_log, site_pair, summary

from teleop.cli.main import main
from teleop.net.watchdog import LOST, WatchdogParams

EXIT_PEER_LOST = 4
#: The watchdog time of the tests that kill or stop a site [s]: longer than the stalls of a
#: loaded 2-core machine (up to 44 ms measured even at the real-time policy), so that the
#: watchdog fires on the kill, not on a stall before it. What these tests check ("fires at
#: the watchdog time plus one period", "zero a fade time after the fire") holds at any value.
WATCHDOG_S = 0.2
WATCHDOG = ["--watchdog-ms", f"{WATCHDOG_S * 1e3:g}"]
FADE_S = WatchdogParams().fade_s  # the master's fade time [s] (the default)


def test_the_slave_holds_when_the_master_is_killed_and_stops_with_its_log(tmp_path):
    extra = ["--peer-timeout", "1.5", *WATCHDOG]
    with site_pair(tmp_path, "paper", 20.0, extra) as (master, slave, _):
        master.wait_for("running")
        time.sleep(2.5)
        master.kill()  # SIGKILL
        assert master.proc.returncode == -signal.SIGKILL
        assert slave.finish(60) == EXIT_PEER_LOST, slave.stderr
    assert "peer lost" in slave.stderr and "Traceback" not in slave.stderr
    s = summary(tmp_path / "slave")
    log = site_log(tmp_path / "slave")
    wall, seq, state = log.column("t_wall"), log.column("rx_seq"), log.column("link_state")
    last = first_index(seq == seq.max())  # the tick that received the master's last packet
    fire = fire_after(state, last)  # the fire on the kill (a stall before it may fire too)
    assert np.all(state[fire:] == LOST)  # lost from the fire to the end: never back up
    assert s["exit"]["status"] == EXIT_PEER_LOST and s["watchdog"]["watchdog_fired"] == fires(state)
    # The last packet was received after row last - 1 was logged and no later than row last
    # was, so the fire (age > watchdog time) comes more than the watchdog time after row
    # last - 1, and within the watchdog time plus the fire's period after row last. Slack: half
    # the watchdog time for the scheduler between a tick's receive and its log row on a busy
    # machine (a watchdog that waited twice as long would still fail).
    period = wall[fire] - wall[fire - 1]
    assert wall[fire] - wall[last - 1] > WATCHDOG_S
    assert wall[fire] - wall[last] <= WATCHDOG_S + max(1e-3, period) + 0.5 * WATCHDOG_S
    after = (wall >= wall[fire]) & (wall <= wall[fire] + 1.0)
    x2 = log.block("x2")[after]
    assert np.max(np.linalg.norm(x2 - x2[0], axis=1)) < 1e-3
    assert np.all(log.column("clutch")[fire + 1 :] == 1.0)  # held until the end


def test_the_master_fades_its_force_when_the_slave_is_killed(tmp_path):
    extra = ["--peer-timeout", "1.0", *WATCHDOG]
    with site_pair(tmp_path, "paper", 20.0, extra) as (master, slave, _):
        master.wait_for("running")
        time.sleep(2.0)
        slave.kill()
        assert master.finish(60) == EXIT_PEER_LOST, master.stderr
    assert "Traceback" not in master.stderr
    log = site_log(tmp_path / "master")
    wall, seq, state = log.column("t_wall"), log.column("rx_seq"), log.column("link_state")
    fire = fire_after(state, first_index(seq == seq.max()))  # the first lost after the kill
    f1 = np.linalg.norm(log.block("f1_k"), axis=1)
    assert f1[fire - 1] > 0.0
    # The gain falls by (time since the last update) / fade time at each tick from the fire's.
    # Row r's update comes after row r - 1 was logged, and the fire's update before its row:
    # so the gain is zero at every row whose previous row was logged a fade time after the fire.
    faded = np.r_[False, wall[:-1] >= wall[fire] + FADE_S]
    assert faded[-1]  # the master stops a peer timeout after the fire, faded
    assert np.all(f1[faded] == 0.0) and np.all(log.block("tau1")[faded] == 0.0)
    assert np.all(np.diff(log.column("gain")[fire:]) <= 0.0)  # a fade, not a jump


def test_a_site_whose_peer_never_comes_stops_after_the_connect_timeout(tmp_path, capsys):
    out = tmp_path / "alone"
    status = main(
        [
            "site",
            "slave",
            "paper",
            "--listen",
            "0",
            "--host",
            "127.0.0.1",
            "--connect-timeout",
            "0.3",
            "--out",
            str(out),
        ]
    )
    assert status == EXIT_PEER_LOST and not out.exists()
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "connect timeout" in err[0]


def test_when_packets_come_back_the_slave_relatches_instead_of_jumping(tmp_path):
    silent_s = 2 * WATCHDOG_S  # the master's silence: twice the watchdog time
    with site_pair(tmp_path, "paper", 5.0, WATCHDOG) as (master, slave, _):
        master.wait_for("running")
        time.sleep(1.0)
        os.kill(master.pid, signal.SIGSTOP)  # the master goes silent ...
        try:
            time.sleep(silent_s)
        finally:
            os.kill(master.pid, signal.SIGCONT)  # ... and comes back
        assert master.finish(60) == 0, master.stderr
        assert slave.finish(30) == 0, slave.stderr
    # The master's stop is its longest period; its packets before it carry stamps up to the
    # tick before that period (or that tick, sent before the stop): the slave's fire on the
    # silence is its first lost row holding one of these (a stall before may fire too).
    mlog = site_log(tmp_path / "master")
    mt, mwall = mlog.column("t"), mlog.column("t_wall")
    stop = int(np.argmax(np.diff(mwall)))
    assert mwall[stop + 1] - mwall[stop] >= silent_s
    log = site_log(tmp_path / "slave")
    state, clutch = log.column("link_state"), log.column("clutch")
    silent = log.column("rx_stamp") >= mt[stop] - 0.5 * (mt[1] - mt[0])
    fire = fire_after(state, first_index(silent))
    back = fire + first_index(state[fire:] != LOST)
    err = np.linalg.norm(log.block("xE_delayed"), axis=1)
    assert err[fire - 1] > 0.01  # still converging from the start error when it went silent
    assert np.all(clutch[fire + 1 : back] == 1.0) and clutch[back + 1] == 0.0
    # re-latched within a few ticks of the first new packet: the mapped master is where the
    # slave is (a master catching up after its stall moves on from there)
    assert err[back : back + 20].min() < 1e-3
    x2 = log.block("x2")
    assert np.max(np.linalg.norm(np.diff(x2[fire - 5 : back + 200], axis=0), axis=1)) < 1e-4
