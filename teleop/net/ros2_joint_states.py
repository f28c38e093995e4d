"""Each site's joint state as ROS 2 ``sensor_msgs/msg/JointState`` over Cyclone DDS.

Optional (``teleop site ... --ros2``, needs the ``cyclonedds`` package): the site publishes
its arm's joint positions [rad], velocities [rad/s] and applied torques [N m] on
``rt/teleop/<site>/joint_states`` (the DDS name of the ROS 2 topic
``/teleop/<site>/joint_states``), best effort, keep last 1, classic CDR (XCDR1), every
``every`` ticks, so that ``ros2 topic echo /teleop/master/joint_states`` on the same network
sees it (a ROS 2 subscriber must use the sensor-data QoS: best effort). The types carry the
ROS 2 type names (``<package>::msg::dds_::<Type>_``), which is what lets ROS 2 match them.
The participant is created before the loop (about 150 ms).
"""

import time
from dataclasses import dataclass

import numpy as np

from teleop.errors import ConfigError


def _types():
    """The three message types (defined on first use: cyclonedds is optional).

    The module has no ``from __future__ import annotations``: cyclonedds reads the field
    types from the evaluated annotations (a string would be looked up in the module).
    """
    from cyclonedds.idl import IdlStruct
    from cyclonedds.idl.types import float64, int32, sequence, uint32

    @dataclass
    class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
        sec: int32
        nanosec: uint32

    @dataclass
    class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
        stamp: Time
        frame_id: str

    @dataclass
    class JointState(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
        header: Header
        name: sequence[str]
        position: sequence[float64]
        velocity: sequence[float64]
        effort: sequence[float64]

    return Time, Header, JointState


_TYPES = None


def message_types():
    """(Time, Header, JointState), defined once per process."""
    global _TYPES
    if _TYPES is None:
        try:
            _TYPES = _types()
        except ImportError:
            raise ConfigError(
                "--ros2 needs the cyclonedds package: pip install cyclonedds, or drop --ros2"
            ) from None
    return _TYPES


def qos():
    """Best effort, keep last 1, classic CDR: what a ROS 2 sensor-data subscriber matches."""
    from cyclonedds.core import Policy, Qos

    return Qos(
        Policy.Reliability.BestEffort,
        Policy.History.KeepLast(1),
        Policy.DataRepresentation(use_cdrv0_representation=True),
    )


def topic_name(site: str) -> str:
    """The DDS topic of a site's joint states."""
    return f"rt/teleop/{site}/joint_states"


class JointStatePublisher:
    """Publishes one site's joint state every ``every`` ticks.

    Args:
        site: ``"master"`` or ``"slave"``.
        joint_names: The arm's joint names.
        every: Publish at every ``every``-th tick (below the control rate).
    """

    def __init__(self, site: str, joint_names: list[str], every: int = 10):
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.pub import DataWriter
        from cyclonedds.topic import Topic

        self.Time, self.Header, self.JointState = message_types()
        self.names, self.every, self.frame = list(joint_names), max(1, int(every)), site
        self._participant = DomainParticipant()
        self.topic = topic_name(site)
        topic = Topic(self._participant, self.topic, self.JointState, qos=qos())
        self._writer = DataWriter(self._participant, topic, qos=qos())
        self.published = 0

    def tick(self, k: int, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> None:
        """Publish at tick k if it is a publishing tick (stamped with the wall clock)."""
        if k % self.every:
            return
        now = time.time()
        sec = int(now)
        stamp = self.Time(sec, int((now - sec) * 1e9))
        msg = self.JointState(
            self.Header(stamp, self.frame), self.names, q.tolist(), v.tolist(), tau.tolist()
        )
        self._writer.write(msg)
        self.published += 1
