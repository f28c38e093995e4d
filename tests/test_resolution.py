"""Robot-dependent checks of a config: what they refuse, and whom a message blames."""

from __future__ import annotations

import pytest

from teleop.catalog import shipped_configs
from teleop.configs import PairConfig
from teleop.errors import ConfigError, DimensionError
from teleop.simulation import Scenario

PAPER = str(shipped_configs()["paper"])


def pair(master: str, slave: str, axes: str) -> PairConfig:
    raw = {"master": {"urdf": master}, "slave": {"urdf": slave}, "task": {"axes": axes}}
    return PairConfig.from_dict(raw, "<flags>")


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("shape.kp", [1.0, 2.0, 3.0], "shape.kp must have 2 entries"),
        ("operator.waypoints", [[0.0, 1.0]], "operator.waypoints[0] must be"),
        ("operator.waypoints", [[1.0, 0.0, 0.0], [0.5, 0.0, 0.0]], "increasing times"),
        ("operator.circle", {"radius_m": 0.01, "frequency_hz": 1.0, "axes": [0, 2]}, "axes"),
        ("mapping.offset", [0.0], "mapping.offset must have 2 entries"),
        ("slave.q0", [0.0], "slave.q0 has 1 entries"),
        ("slave.q0", [9.0, 0.0, 0.0], "slave.q0[0] = 9 is outside the joint limits"),
    ],
)
def test_a_bad_value_given_as_a_change_is_blamed_on_the_changes(key, value, message):
    config = PairConfig.load("paper").with_overrides({key: value})
    with pytest.raises((ConfigError, DimensionError)) as err:
        Scenario.from_config(config)
    assert message in str(err.value)
    assert str(err.value).endswith(f"(in the changes to {PAPER})")


def test_a_bad_value_in_the_file_is_blamed_on_the_file_next_to_other_changes(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(
        PairConfig.load("paper").with_overrides({"shape.kp": [1.0, 2.0, 3.0]}).to_toml()
    )
    config = PairConfig.load(path).with_overrides(duration_s=1.0)
    with pytest.raises(ConfigError, match="shape.kp must have 2 entries") as err:
        Scenario.from_config(config)
    assert str(err.value).endswith(f"(in {path})")


def test_a_change_inside_a_list_blames_the_changes_for_the_whole_list():
    config = PairConfig.load("paper").with_overrides({"walls.0.stiffness": [1.0, 2.0, 3.0]})
    with pytest.raises(ConfigError, match=r"walls\[0\].stiffness.*\(in the changes to"):
        Scenario.from_config(config)


def test_the_resolved_config_keeps_the_changed_keys_but_not_its_own_defaults():
    config = PairConfig.load("paper").with_overrides(duration_s=0.5)
    resolved = Scenario.from_config(config).config
    assert resolved.changed == ("duration_s",)
    assert resolved.origin("shape.kp") == PAPER


@pytest.mark.parametrize(
    "master, slave, axes, message",
    [
        ("planar_3r", "panda", "xyz", "master 'planar_3r'.*rank 2.*along z.*another master"),
        ("phantom_omni_3dof", "planar_3r", "xyz", "slave 'planar_3r'.*rank 2.*--task xy"),
    ],
)
def test_an_arm_that_can_never_move_a_task_axis_is_refused(master, slave, axes, message):
    with pytest.raises(DimensionError, match=message):
        Scenario.from_config(pair(master, slave, axes))


def test_a_singular_start_pose_of_a_capable_arm_is_accepted():
    config = PairConfig.load("paper").with_overrides({"slave.q0": [0.0, 0.0, 0.0]})
    Scenario.from_config(config)  # q0 singular for xy, the arm is not: no error


@pytest.mark.parametrize(
    "master, message",
    [
        ("panda", r"no task has dimension 7 \(tasks and dimensions: x 1, .*xyz 3, pose 6\)"),
        ("ur5", r"choose --task pose \(task.axes in a config; dimension 6\) or another master"),
    ],
)
def test_a_master_that_is_not_square_is_told_the_tasks_that_exist(master, message):
    with pytest.raises(DimensionError, match=message) as err:
        Scenario.from_config(pair(master, "panda", "xyz"))
    assert "dimension 7 or" not in str(err.value)


def test_an_operator_csv_given_as_a_change_is_blamed_on_the_changes(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    config = PairConfig.load("paper").with_overrides({"operator.csv": "nope.csv"})
    expected = (
        f"cannot read operator.csv {str(tmp_path / 'nope.csv')!r} (in the changes to {PAPER})"
    )
    with pytest.raises(ConfigError, match="No such file") as err:
        Scenario.from_config(config)
    assert str(err.value).startswith(expected)


def test_a_pair_refused_after_a_change_of_its_task_is_blamed_on_the_changes():
    config = PairConfig.load("paper").with_overrides({"task.axes": "xyz"})
    with pytest.raises(DimensionError, match="choose --task xy or xz or yz") as err:
        Scenario.from_config(config)
    assert str(err.value).endswith(f"(in the changes to {PAPER})")
