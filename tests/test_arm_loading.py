"""A URDF or an end-effector frame that is not found names its config key and where it came
from: the config's file, or the changes to it (``--set``, flags)."""

from __future__ import annotations

import pytest

from teleop.catalog import shipped_configs
from teleop.cli.main import main
from teleop.configs import PairConfig
from teleop.errors import FrameNotFoundError, RobotModelError
from teleop.simulation import Scenario
from teleop.simulation.arm_loading import load_arm

PAPER = shipped_configs()["paper"]


@pytest.mark.parametrize(
    "key, value, error, message",
    [
        ("master.urdf", "nope.urdf", RobotModelError, "master.urdf: URDF file '"),
        ("slave.urdf", "no_such_robot", RobotModelError, "slave.urdf: no robot 'no_such_robot'"),
        ("slave.frame", "nope", FrameNotFoundError, "slave.frame: frame 'nope' not found in"),
        ("master.frame", "nope", FrameNotFoundError, "master.frame: frame 'nope' not found in"),
    ],
)
def test_a_bad_urdf_or_frame_given_as_a_change_names_its_key_and_the_changes(
    key, value, error, message
):
    config = PairConfig.load("paper").with_overrides({key: value})
    with pytest.raises(error) as err:
        Scenario.from_config(config)
    assert str(err.value).startswith(message)
    assert str(err.value).endswith(f"(in the changes to {PAPER})")


def test_a_bad_frame_in_the_config_file_names_the_file(tmp_path):
    path = tmp_path / "pair.toml"
    path.write_text(
        '[master]\nurdf = "phantom_omni_2dof"\n[slave]\nurdf = "planar_3r"\nframe = "nope"\n'
        '[task]\naxes = "xy"\n',
        encoding="utf-8",
    )
    with pytest.raises(FrameNotFoundError) as err:
        Scenario.from_config(PairConfig.load(path))
    assert str(err.value).startswith("slave.frame: frame 'nope' not found in robot")
    assert str(err.value).endswith(f"(in {path})")


def test_a_config_built_in_code_gives_the_key_and_no_origin():
    config = PairConfig.load("paper")
    section = config.model.slave.model_copy(update={"frame": "nope"})
    with pytest.raises(FrameNotFoundError) as err:
        load_arm(section, "xyz", "slave", lambda *keys: "<dict>")
    assert str(err.value).startswith("slave.frame: ") and not str(err.value).endswith(")")


def test_teleop_run_with_a_missing_urdf_is_one_line_naming_the_key_exit_2(tmp_path, capsys):
    out = tmp_path / "x"
    argv = ["run", "paper", "--set", "master.urdf=nope.urdf", "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("teleop run: error: master.urdf: URDF file ")
    assert err[0].endswith(f"(in the changes to {PAPER})") and not out.exists()
