"""Paths in a config: relative to the config file's folder, or on the command line to the
current folder; stored absolute, so a run's own config.toml repeats it from anywhere."""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import pytest
from cli_helpers import run_cli

from teleop.catalog import packaged_urdfs, shipped_configs
from teleop.configs import PairConfig
from teleop.simulation.run_folder import load_run

RUN = ["--duration", "0.05", "--no-plots"]
CUSTOM = """
name = "u2"
[task]
axes = "xy"
[master]
urdf = "phantom_omni_2dof"
[slave]
urdf = "my3r.urdf"
"""


@pytest.fixture
def cfg2(tmp_path, monkeypatch) -> Path:
    """``tmp_path/cfg2`` holding u.toml and the URDF it names (my3r.urdf); cwd: tmp_path."""
    folder = tmp_path / "cfg2"
    folder.mkdir()
    shutil.copy(packaged_urdfs()["planar_3r"], folder / "my3r.urdf")
    (folder / "u.toml").write_text(CUSTOM)
    (folder / "ok2.csv").write_text("t, x, y\n0.0, 0.0, 0.0\n0.1, 0.01, 0.0\n")
    monkeypatch.chdir(tmp_path)
    return folder


def test_a_relative_urdf_in_a_config_is_read_from_the_config_folder(cfg2):
    config = PairConfig.load("cfg2/u.toml")
    assert config["slave"]["urdf"] == str(cfg2 / "my3r.urdf")
    assert config["master"]["urdf"] == "phantom_omni_2dof"  # a shipped name stays a name


def test_a_relative_operator_csv_in_a_config_is_read_from_the_config_folder(cfg2):
    (cfg2 / "u.toml").write_text(CUSTOM + '[operator]\ncsv = "ok2.csv"\n')
    config = PairConfig.load("cfg2/u.toml")
    assert config["operator"]["csv"] == str(cfg2 / "ok2.csv")


def test_a_relative_path_on_the_command_line_is_read_from_the_current_folder(cfg2):
    flags = PairConfig.from_dict(
        {"master": {"urdf": "phantom_omni_2dof"}, "slave": {"urdf": "cfg2/my3r.urdf"}}
    )
    assert flags["slave"]["urdf"] == str(cfg2 / "my3r.urdf")
    changed = PairConfig.load("cfg2/u.toml").with_overrides({"operator.csv": "cfg2/ok2.csv"})
    assert changed["operator"]["csv"] == str(cfg2 / "ok2.csv")


def test_a_custom_robot_run_repeats_from_its_own_config_anywhere(cfg2, capsys, monkeypatch):
    code, err = run_cli(["run", "cfg2/u.toml", "--out", "u2", *RUN], capsys)
    assert code == 0, err
    written = tomllib.loads((cfg2.parent / "u2" / "config.toml").read_text())
    assert written["slave"]["urdf"] == str(cfg2 / "my3r.urdf")
    elsewhere = cfg2.parent / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert load_run(cfg2.parent / "u2").config["slave"]["urdf"] == str(cfg2 / "my3r.urdf")
    code, err = run_cli(["run", cfg2.parent / "u2" / "config.toml", "--out", "u3", *RUN], capsys)
    assert code == 0, err


def test_a_custom_robot_run_from_flags_stores_the_absolute_path(cfg2, capsys):
    flags = ["--master", "phantom_omni_2dof", "--slave", "cfg2/my3r.urdf", "--task", "xy"]
    code, err = run_cli(["run", *flags, "--out", "u4", *RUN], capsys)
    assert code == 0, err
    written = tomllib.loads((cfg2.parent / "u4" / "config.toml").read_text())
    assert written["slave"]["urdf"] == str(cfg2 / "my3r.urdf")


@pytest.mark.parametrize("name", sorted(shipped_configs()))
def test_shipped_configs_keep_their_robot_names(name):
    raw = tomllib.loads(shipped_configs()[name].read_text())
    config = PairConfig.load(name)
    for arm in ("master", "slave"):
        assert config[arm]["urdf"] == raw[arm]["urdf"]


def test_an_old_run_folder_naming_its_urdf_from_the_current_folder_is_still_read(
    cfg2, tmp_path, capsys
):
    """Run folders written before paths were read from the config's folder stored them
    relative to the current folder: such a path, with no file beside the config, is read
    from there; one beside the config wins."""
    shutil.copy(cfg2 / "my3r.urdf", tmp_path / "my3r.urdf")  # cwd: tmp_path
    code, err = run_cli(["run", "cfg2/u.toml", *RUN, "--out", "old"], capsys)
    assert code == 0, err
    (tmp_path / "old" / "config.toml").write_text(CUSTOM)  # as the old code wrote it
    assert load_run(tmp_path / "old").config["slave"]["urdf"] == str(tmp_path / "my3r.urdf")
    shutil.copy(cfg2 / "my3r.urdf", tmp_path / "old" / "my3r.urdf")
    assert load_run(tmp_path / "old").config["slave"]["urdf"] == str(tmp_path / "old" / "my3r.urdf")
