"""The slave site's loop in process: both sites ticked back to back over loopback UDP sockets.

No process is started and nothing is paced: each tick the master site sends its state, the
slave site receives it (loopback delivers at once), controls, logs and advances its plant.
The two loops share a session agreed beforehand (``loopback_sessions``: a slave acts on
nothing outside a session, and there is no handshake here).
"""

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.net.build import ROLES, NetParams, loopback_sessions, site_loop
from teleop.net.udp_channel import UdpEndpoint
from teleop.simulation import Scenario
from teleop.simulation.run_log import RunLog

TICKS = 200
DROP = {"objects.1.pos": [0.39, 0.0, 0.50]}  # panda_box's box 5 cm above the table: it falls


def _site_logs(config: PairConfig, ticks: int):
    """Both sites' logs of ``ticks`` + 1 ticks, master first in each tick (127.0.0.1 only)."""
    a, b = UdpEndpoint(0, None, "127.0.0.1"), UdpEndpoint(0, None, "127.0.0.1")
    try:
        a.peer, b.peer = ("127.0.0.1", b.port), ("127.0.0.1", a.port)
        sessions = loopback_sessions(Scenario.from_config(config), a, b, NetParams())
        loops = [
            site_loop(role, Scenario.from_config(config), e, NetParams(), session)
            for role, e, session in zip(ROLES, (a, b), sessions, strict=True)
        ]
        logs = [RunLog(loop.layout()) for loop in loops]
        for k in range(ticks + 1):
            for loop, log in zip(loops, logs, strict=True):
                assert loop.tick(k, k * loop.dt, log) is None
    finally:
        a.close()
        b.close()
    return loops, [log.view() for log in logs]


@pytest.fixture(scope="module")
def dropped_box():
    """The slave site's loop and log, and ``teleop run``'s log, of the box dropped 5 cm."""
    config = PairConfig.load("panda_box").with_overrides(DROP, duration_s=TICKS * 1e-3)
    loops, (_, slave) = _site_logs(config, TICKS)
    run = Scenario.from_config(config).run()
    assert run.diverged is None
    return loops[1], slave, run.log.view()


def _pose_groups(layout):
    return [g for g in layout.groups if g.name.startswith("pose_")]


def test_the_slave_site_logs_the_loose_objects_poses_with_teleop_runs_columns(dropped_box):
    loop, slave, run = dropped_box
    assert loop.objects == ("box",)  # the table is fixed: no pose
    assert _pose_groups(slave.layout) == _pose_groups(run.layout)  # names, sizes, units
    assert [g.name for g in _pose_groups(slave.layout)] == ["pose_box"]
    assert slave.layout.groups[-1].name == "pose_box"  # after the link columns, as in a run
    pose = slave.block("pose_box")
    assert np.allclose(pose[0], [0.39, 0.0, 0.50, 1.0, 0.0, 0.0, 0.0])  # where configured
    assert np.allclose(np.linalg.norm(pose[:, 3:], axis=1), 1.0)


def test_the_slave_sites_objects_move_as_in_teleop_run_of_the_same_config(dropped_box):
    _, slave, run = dropped_box
    pose, ref = slave.block("pose_box"), run.block("pose_box")
    assert pose.shape == ref.shape == (TICKS + 1, 7)
    assert pose[0, 2] - pose[:, 2].min() > 0.04  # it fell onto the table (5 cm)
    # the same plant under the same slave torques (the arm agrees to 1e-18 rad here)
    assert np.max(np.abs(pose - ref)) < 1e-12
    assert np.max(np.abs(slave.block("q2") - run.block("q2"))) < 1e-12


def test_a_slave_site_on_the_pinocchio_plant_logs_no_pose():
    config = PairConfig.load("paper").with_overrides(duration_s=0.01)
    loops, (_, slave) = _site_logs(config, 3)
    assert loops[1].objects == () and not _pose_groups(slave.layout)
    assert slave.rows == 4 and slave.layout.groups[-1].name == "gain"
