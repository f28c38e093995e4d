"""The sites' joint states as ROS 2 sensor_msgs/JointState over Cyclone DDS (loopback only)."""

import time

import numpy as np
import pytest
from net_helpers import site_pair, summary

pytest.importorskip("cyclonedds", reason="the optional ROS 2 output needs cyclonedds")

from teleop.net.ros2_joint_states import message_types, qos, topic_name  # noqa: E402

#: Cyclone DDS on the loopback interface only, unicast discovery to 127.0.0.1.
LOOPBACK = (
    '<CycloneDDS><Domain><General><Interfaces><NetworkInterface address="127.0.0.1"/>'
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><Peers>"
    '<Peer address="127.0.0.1"/></Peers><ParticipantIndex>auto</ParticipantIndex>'
    "</Discovery></Domain></CycloneDDS>"
)


def test_both_sites_publish_their_joint_states_below_the_control_rate(tmp_path, monkeypatch):
    monkeypatch.setenv("CYCLONEDDS_URI", LOOPBACK)
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic

    _, _, JointState = message_types()
    participant = DomainParticipant()
    readers = {
        site: DataReader(
            participant, Topic(participant, topic_name(site), JointState, qos=qos()), qos=qos()
        )
        for site in ("master", "slave")
    }
    got = {"master": [], "slave": []}
    duration = 3.0
    with site_pair(tmp_path, "paper", duration, ["--ros2"]) as (master, slave, _):
        master.wait_for("running")
        end = time.monotonic() + duration + 30
        while master.proc.poll() is None and time.monotonic() < end:
            for site, reader in readers.items():
                got[site] += [s for s in reader.take(N=100) if isinstance(s, JointState)]
            time.sleep(0.005)
        assert master.finish(30) == 0, master.stderr
        assert slave.finish(30) == 0, slave.stderr
    for site, n in (("master", 2), ("slave", 3)):
        msgs = got[site]
        published = summary(tmp_path / site)["ros2"]["published"]
        assert published == int(duration * 1000) // 10 + 1  # every 10th tick: 100 Hz
        assert len(msgs) > 0.5 * published  # best effort: most of them arrive
        assert all(len(m.position) == len(m.velocity) == len(m.effort) == n for m in msgs)
        assert all(m.header.frame_id == site and len(m.name) == n for m in msgs)
        stamps = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in msgs])
        assert np.all(np.diff(stamps) > 0)
    # the slave's first joint angle starts at the config's q0 (1.57 rad)
    assert abs(got["slave"][0].position[0] - 1.57) < 0.05
