"""Bad input: clear errors of the project's own type, naming the way out."""

from __future__ import annotations

import numpy as np
import pytest

from teleop import Robot, TeleopError
from teleop.configs import PairConfig
from teleop.errors import (
    ConfigError,
    DimensionError,
    FrameNotFoundError,
    RobotModelError,
    TaskSpaceError,
)
from teleop.simulation import Scenario


def test_missing_file_lists_the_shipped_urdfs(tmp_path):
    with pytest.raises(RobotModelError, match="not found.*planar_3r"):
        Robot.from_urdf(tmp_path / "nope.urdf")


def test_malformed_xml_is_reported(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(RobotModelError, match="not well-formed XML"):
        Robot.from_urdf(bad)


def test_non_robot_root_is_reported(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<sdf/>")
    with pytest.raises(RobotModelError, match="expected <robot>"):
        Robot.from_urdf(bad)


def test_invalid_urdf_is_reported(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text(
        "<robot name='x'><link name='a'/><joint name='j' type='revolute'>"
        "<parent link='a'/><child link='missing'/></joint></robot>"
    )
    with pytest.raises(RobotModelError):
        Robot.from_urdf(bad)


def test_missing_frame_lists_the_frames():
    with pytest.raises(FrameNotFoundError, match="frames: .*'ee'"):
        Robot.from_urdf("planar_3r", frame="tool")


@pytest.mark.parametrize("task", ["xx", "xw", "", "yx", 3])
def test_invalid_task_lists_the_valid_axis_sets(task):
    with pytest.raises(TaskSpaceError, match="'xy'"):
        Robot.from_urdf("planar_3r", task=task)


def test_wrong_q_length_names_nq(slave):
    with pytest.raises(DimensionError, match="expected nq = 3"):
        slave.update(np.zeros(2))


def test_unknown_example_robot_data_name_lists_robots():
    with pytest.raises(RobotModelError, match="'panda'"):
        Robot.from_example_robot_data("pandas")


def test_unknown_config_key_names_the_valid_keys():
    with pytest.raises(ConfigError, match="unknown key 'gains'.*'shape'"):
        PairConfig.from_dict({"gains": 1})
    with pytest.raises(ConfigError, match=r"\[shape\].*'kp', 'kv'"):
        PairConfig.from_dict(
            {"master": {"urdf": "a"}, "slave": {"urdf": "b"}, "shape": {"kp": 1, "kv": 1, "ki": 2}}
        )


def test_unknown_config_name_lists_the_shipped():
    with pytest.raises(ConfigError, match="'paper'"):
        PairConfig.load("papr")


def test_initial_q_outside_the_limits_is_refused():
    config = PairConfig.load("paper")
    config.data["master"]["q0"] = [2.5, 0.0]
    with pytest.raises(ConfigError, match="outside the joint limits"):
        Scenario.from_config(config)


def test_errors_share_one_root():
    for err in (RobotModelError, FrameNotFoundError, TaskSpaceError, DimensionError, ConfigError):
        assert issubclass(err, TeleopError)
