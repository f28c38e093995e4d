"""The typed config model: one-line errors with key path and value, overrides, resolution."""

from __future__ import annotations

import copy
import math

import pytest

from teleop.configs import PairConfig, PairConfigModel
from teleop.configs.config_errors import TASK_TAGS
from teleop.configs.config_model import IntegratorName, Mode
from teleop.configs.config_types import UNION_TAGS
from teleop.configs.overrides import parse_assignment
from teleop.decomposition.passive_decomposition import MODES
from teleop.errors import ConfigError
from teleop.simulation.resolution import resolve
from teleop.simulation.scenario import Scenario

ARMS = {"master": {"urdf": "phantom_omni_2dof"}, "slave": {"urdf": "planar_3r"}}


def refused(**sections) -> str:
    with pytest.raises(ConfigError) as err:
        PairConfig.from_dict({**ARMS, **sections})
    message = str(err.value)
    assert "\n" not in message and "pydantic" not in message.lower()
    return message


@pytest.mark.parametrize(
    "sections, message",
    [
        ({"shape": {"kp": [7.5, -5.0]}}, "shape.kp[1] must be >= 0, got -5.0"),
        ({"shape": {"kv": math.nan}}, "shape.kv must be a finite number, got nan"),
        ({"duration_s": "ten"}, "duration_s must be a number, got 'ten'"),
        ({"duration_s": math.inf}, "duration_s must be a finite number, got inf"),
        ({"duration_s": 1e6}, "duration_s must be <= 3600, got 1000000.0"),
        ({"duration_s": 0.0}, "duration_s must be > 0, got 0.0"),
        ({"control_rate_hz": 0}, "control_rate_hz must be > 0, got 0"),
        ({"saturate_torques": "false"}, "saturate_torques must be true or false, got 'false'"),
        ({"master": {"urdf": "x", "gravity": "no"}}, "master.gravity must be true or false"),
        ({"name": "../../x"}, "name must be a plain file name"),
        ({"name": "/tmp/abs"}, "name must be a plain file name"),
        ({"name": ""}, "name must be a plain file name"),
        ({"mapping": {"rotation_rpy": [0.0, 0.0]}}, "mapping.rotation_rpy must have 3 entries"),
        ({"mapping": {"scale": math.nan}}, "mapping.scale must be a finite number, got nan"),
        ({"operator": {"clutch": [[0.2]]}}, "operator.clutch[0] must have 2 entries"),
        ({"operator": {"clutch": [[2.0, 1.0]]}}, "operator.clutch[0] must release after"),
        ({"operator": {"waypoints": [[0.0, math.nan]]}}, "operator.waypoints[0][1] must be a"),
        ({"operator": {"waypoints": [[-1.0, "start"]]}}, "operator.waypoints[0][0] must be >="),
        ({"singular_threshold": -1}, "singular_threshold must be >= 0, got -1"),
        ({"mode": "papr"}, "mode must be one of 'paper', 'consistent', got 'papr'"),
        (
            {"walls": [{"faces": [{"point": [0, 0], "normal": [0, 0]}], "stiffness": 1.0}]},
            "walls[0].faces[0].normal must not be zero",
        ),
        (
            {"walls": [{"faces": [{"point": [0, 0], "normal": [1, 0]}], "stiffness": -1.0}]},
            "walls[0].stiffness must be >= 0, got -1.0",
        ),
        (
            {"null_space": {"tasks": [{"type": "joint_difference", "joints": [1, 1]}]}},
            "null_space.tasks[0].joints must name two different joints",
        ),
        ({"null_space": {"tasks": [{"type": "spin"}]}}, "null_space.tasks[0].type must be one"),
        ({"physics_rate_hz": 1500.0}, "physics_rate_hz must be a whole multiple"),
        (
            {"duration_s": 3000.0, "control_rate_hz": 10000.0, "physics_rate_hz": 10000.0},
            "duration_s times control_rate_hz must be at most",
        ),
    ],
)
def test_a_bad_value_is_one_line_with_the_key_path_and_the_value(sections, message):
    assert message in refused(**sections)


def test_an_unknown_key_names_the_valid_ones():
    assert "unknown key 'ki' in [shape]; valid keys: 'kp', 'kv'" in refused(shape={"ki": 1})
    assert "unknown key 'gains' in the config" in refused(gains=1)


def test_a_missing_key_names_its_table():
    assert refused(master={"frame": "ee"}) == "missing key 'urdf' in [master]"


def test_union_tags_are_not_key_names():
    keys = set()

    def collect(model):
        for name, field in model.model_fields.items():
            keys.add(name)
            for arg in getattr(field.annotation, "__args__", ()):
                if isinstance(arg, type) and hasattr(arg, "model_fields"):
                    collect(arg)
            if hasattr(field.annotation, "model_fields"):
                collect(field.annotation)

    collect(PairConfigModel)
    assert keys and not keys & (UNION_TAGS | TASK_TAGS)


def test_mode_and_integrator_names_match_the_implementations():
    from teleop.simulation.simulator import INTEGRATORS

    assert set(Mode.__args__) == set(MODES)
    assert set(IntegratorName.__args__) == set(INTEGRATORS)


def test_overrides_take_dotted_keys_and_leave_the_original_alone():
    paper = PairConfig.load("paper")
    before = copy.deepcopy(paper.data)
    changed = paper.with_overrides({"shape.kp": [8.0, 5.0], "walls.0.stiffness": 3.0})
    assert changed["shape"]["kp"] == [8.0, 5.0] and changed["walls"][0]["stiffness"] == 3.0
    assert changed.with_overrides(duration_s=2.0)["duration_s"] == 2.0
    assert paper.data == before


@pytest.mark.parametrize(
    "key, message",
    [
        ("shape.kq", "no 'kq' in [shape]; valid keys: 'kp'"),
        ("walls.3.stiffness", "'3' is not an entry of walls, which has 1"),
        ("duration_s.x", "duration_s is a value, not a table"),
    ],
)
def test_an_override_of_an_unknown_key_names_the_valid_ones(key, message):
    with pytest.raises(ConfigError, match="unknown config key|config key") as err:
        PairConfig.load("paper").with_overrides({key: 1.0})
    assert message in str(err.value)


def test_an_override_is_validated_like_the_file():
    with pytest.raises(ConfigError, match=r"shape.kp\[0\] must be >= 0, got -8.0"):
        PairConfig.load("paper").with_overrides({"shape.kp": [-8.0, 5.0]})


@pytest.mark.parametrize(
    "text, key, value",
    [
        ("shape.kp=[8.0,5.0]", "shape.kp", [8.0, 5.0]),
        ("mode=paper", "mode", "paper"),
        ('mode="paper"', "mode", "paper"),
        ("saturate_torques=false", "saturate_torques", False),
        ("duration_s = 2", "duration_s", 2),
    ],
)
def test_set_values_are_toml(text, key, value):
    assert parse_assignment(text) == (key, value)


def test_set_without_a_value_is_refused():
    with pytest.raises(ConfigError, match="is not KEY=VALUE"):
        parse_assignment("shape.kp")


def test_resolution_is_pure_and_fills_the_robot_defaults():
    config = PairConfig.from_dict({**ARMS, "task": {"axes": "xy"}, "duration_s": 2.0})
    before = copy.deepcopy(config.data)
    scenario = Scenario.from_config(config)
    assert config.data == before  # the input is not written into
    resolved = resolve(config, scenario.master, scenario.slave)
    assert resolved == scenario.config  # the same function of (config, robots)
    assert len(resolved["shape"]["kp"]) == 2 and len(resolved["null_space"]["gain"]) == 3
    assert len(resolved["master"]["q0"]) == 2 and resolved["settling_time_s"] == 0.5
    assert resolved["operator"]["waypoints"][0][0] == pytest.approx(0.2)


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"shape.kp": [1.0, 2.0, 3.0]}, "shape.kp must have 2 entries (one per task coordinate)"),
        ({"observer.kf": [1.0]}, "observer.kf must have 2 entries (one per master joint)"),
        (
            {"null_space.tasks": [{"type": "joint_difference", "joints": [1, 3]}]},
            "null_space.tasks[0].joints must be slave joint indices 0 .. 2",
        ),
        ({"operator.waypoints": [[0.0, 0.1, 0.2, 0.3]]}, "operator.waypoints[0] must be"),
        (
            {"walls.0.faces": [{"point": [0.0, 0.0, 0.0], "normal": [1.0, 0.0, 0.0]}]},
            "walls[0].faces[0].point must have 2 entries",
        ),
    ],
)
def test_lengths_and_indices_are_checked_against_the_robots(changes, message):
    config = PairConfig.load("paper").with_overrides(changes)
    with pytest.raises(ConfigError) as err:
        Scenario.from_config(config)
    assert message in str(err.value)


def test_a_wrong_mode_through_the_python_api_is_a_config_error():
    config = PairConfig.load("paper")
    config.data["mode"] = "inverse"  # the dict is re-checked when a run is built
    with pytest.raises(ConfigError, match="mode must be one of 'paper', 'consistent'"):
        Scenario.from_config(config)
