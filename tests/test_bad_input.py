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


def pair(**sections):
    raw = {
        "master": {"urdf": "phantom_omni_3dof"},
        "slave": {"urdf": "panda"},
        "task": {"axes": "xyz"},
    }
    for key, value in sections.items():
        raw[key] = {**raw.get(key, {}), **value} if isinstance(value, dict) else value
    return PairConfig.from_dict(raw)


def test_master_not_square_in_the_task_names_the_dimensions():
    with pytest.raises(DimensionError, match="n1 = 3 joints.*dimension 2.*square"):
        Scenario.from_config(pair(task={"axes": "xy"}))


def test_slave_with_fewer_joints_than_the_task_is_refused():
    with pytest.raises(DimensionError, match="n2 = 3 joints, fewer than the task"):
        Scenario.from_config(
            pair(master={"urdf": "ur5"}, slave={"urdf": "planar_3r"}, task={"axes": "pose"})
        )


def test_initial_q_of_the_wrong_length_is_refused():
    with pytest.raises(DimensionError, match="slave.q0 has 2 entries, expected nq = 7"):
        Scenario.from_config(pair(slave={"q0": [0.0, 0.0]}))


def test_unknown_key_in_an_arm_names_the_valid_keys():
    with pytest.raises(ConfigError, match=r"unknown key 'joint' in \[slave\].*'urdf'"):
        pair(slave={"joint": 1})


def test_unknown_anchoring_lists_the_valid_ones():
    with pytest.raises(
        ConfigError, match="mapping.anchoring must be one of 'relative', 'absolute', got 'floating'"
    ):
        Scenario.from_config(pair(mapping={"anchoring": "floating"}))
