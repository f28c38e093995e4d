"""The command line: inspect, list, run; errors are one line and a non-zero exit."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from cli_helpers import assert_refused

from teleop.cli.main import main


def teleop(*args, cwd):
    """Run the CLI from ``cwd``, away from the source tree, as a user would."""
    return subprocess.run(
        [sys.executable, "-m", "teleop", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def test_inspect_prints_joints_masses_and_matrices(capsys):
    assert main(["inspect", "planar_3r", "--task", "xy", "--q", "0.1", "0.2", "0.3"]) == 0
    out = capsys.readouterr().out
    for word in ("joint1", "joint3", "mass [kg]", "M(q) [kg m^2]", "J(q)", "x(q) [m]"):
        assert word in out


def test_inspect_example_robot_data(capsys):
    assert main(["inspect", "ur5", "--frame", "tool0"]) == 0
    assert "shoulder_pan_joint" in capsys.readouterr().out


def test_list_names_the_paper_config_and_robots(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "paper" in out and "phantom_omni_2dof" in out and "panda" in out


def test_list_names_the_shipped_sweeps_that_teleop_sweep_loads_by_name(capsys):
    from teleop.sweep.spec import SweepSpec

    assert main(["list"]) == 0
    out = capsys.readouterr().out
    sweeps = out.split("sweeps (teleop sweep NAME):\n")[1].split("shipped URDFs:")[0]
    names = [line.split()[0] for line in sweeps.splitlines()]
    assert "delay_stability" in names and "shape_gains" in names
    assert all(SweepSpec.load(name).name for name in names)


@pytest.mark.parametrize(
    "args, message",
    [
        (["inspect", "nope.urdf"], "not found"),
        (["inspect", "planar_3r", "--frame", "tool"], "frames:"),
        (["inspect", "planar_3r", "--task", "xq"], "valid tasks"),
        (["inspect", "planar_3r", "--q", "0", "0"], "expected nq = 3"),
        (["inspect", "planar_3r", "--q", "nan", "0", "0"], "not finite"),
        (["run", "nonexistent_config"], "shipped configs"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, monkeypatch, capsys, args, message):
    monkeypatch.chdir(tmp_path)
    assert_refused(args, capsys, tmp_path, message)


def test_bad_input_from_the_installed_command_is_one_line_and_exit_2(tmp_path):
    proc = teleop("run", "paper", "--set", "shape.kp=[-1.0,5.0]", cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.startswith("teleop run: error: shape.kp[0] must be >= 0, got -1.0 (in ")
    assert proc.stderr.endswith("paper.toml)\n") and proc.stderr.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_run_writes_log_summary_and_config_and_refuses_to_overwrite(tmp_path):
    out = tmp_path / "run"
    proc = teleop("run", "paper", "--duration", "0.3", "--out", str(out), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    for key in ("mode", "n1", "n2", "coordination_error_m", "energy", "real_time_factor"):
        assert key in summary
    header = (out / "log.csv").read_text().splitlines()[0].split(",")
    assert header[:3] == ["t", "q1_0", "q1_1"] and "W_env" in header
    assert len((out / "log.csv").read_text().splitlines()) == 302  # header + 301 ticks
    before = (out / "log.csv").read_text()
    again = teleop("run", "paper", "--duration", "0.3", "--out", str(out), cwd=tmp_path)
    assert again.returncode == 2 and "--force" in again.stderr
    assert (out / "log.csv").read_text() == before
    # the written config repeats the run
    rerun = teleop("run", str(out / "config.toml"), "--out", str(tmp_path / "rerun"), cwd=tmp_path)
    assert rerun.returncode == 0, rerun.stderr
    assert (tmp_path / "rerun" / "log.csv").read_text() == before


def test_run_with_the_real_time_integrator_records_it(tmp_path):
    out = tmp_path / "semi"
    args = ("run", "paper", "--duration", "0.5", "--integrator", "semi_implicit", "--no-plots")
    proc = teleop(*args, "--out", str(out), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["integrator"] == "semi_implicit"
    assert 'integrator = "semi_implicit"' in (out / "config.toml").read_text()
    assert summary["energy"]["balance_residual_rel"] < 1e-3


def test_diverging_run_exits_non_zero_and_keeps_its_log(tmp_path):
    out = tmp_path / "run100"
    proc = teleop(
        "run", "paper", "--duration", "4", "--control-rate", "100", "--out", str(out), cwd=tmp_path
    )
    assert proc.returncode == 3
    assert "diverged at t =" in proc.stderr and "Traceback" not in proc.stderr
    assert json.loads((out / "summary.json").read_text())["diverged"]["cause"]
    assert (out / "log.csv").exists()


def test_run_from_flags_alone_writes_a_repeatable_config(tmp_path):
    out = tmp_path / "flags"
    proc = teleop(
        "run",
        "--master",
        "phantom_omni_3dof",
        "--slave",
        "ur5",
        "--task",
        "xyz",
        "--duration",
        "1",
        "--out",
        str(out),
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["n1"], summary["n2"]) == (3, 6)
    assert summary["settling_time_s"] == 0.25
    config = (out / "config.toml").read_text()
    assert "kp = [" in config and "q0 = [" in config  # computed defaults are written down


@pytest.mark.parametrize(
    "args, message",
    [
        (["run", "--master", "ur5", "--slave", "panda", "--task", "xyz"], "square"),
        (["run", "--master", "phantom_omni_3dof"], "--slave"),
        (["run", "paper", "--master", "ur5"], "use --set master.urdf=..."),
        (["run", "paper", "--task", "pose"], "--task (a pair built from flags) cannot be given"),
        (["run", "paper", "--master-q", "0", "0"], "CONFIG 'paper'; to change the config use"),
        (["run", "paper", "--slave-frame", "x", "--task", "xy"], "--slave-frame, --task"),
        (["run", "--master", "bad.urdf", "--slave", "panda"], "not found"),
        (
            ["run", "--master", "phantom_omni_3dof", "--slave", "panda", "--slave-q", "0"],
            "expected nq = 7",
        ),
    ],
)
def test_bad_pair_flags_are_one_line_and_exit_2(tmp_path, monkeypatch, capsys, args, message):
    monkeypatch.chdir(tmp_path)
    assert_refused([*args, "--out", "o"], capsys, tmp_path, message)
    assert not (tmp_path / "o").exists()  # nothing written


def _help(command: str, capsys) -> str:
    with pytest.raises(SystemExit):
        main([command, "--help"])
    return " ".join(capsys.readouterr().out.split())  # (argparse wraps lines)


def test_inspect_help_names_every_task_it_accepts(capsys):
    from teleop.robot.task_space import TASK_SPECS

    text = _help("inspect", capsys)
    assert f"task axes: {', '.join(TASK_SPECS)}" in text and "pose" in TASK_SPECS


def test_site_help_names_the_ros2_topic_a_ros2_user_echoes(capsys):
    from teleop.net.ros2_joint_states import topic_name

    text = _help("site", capsys)
    assert "ROS 2 topic /teleop/<site>/joint_states (DDS name rt/teleop/<site>/" in text
    assert topic_name("slave") == "rt/teleop/slave/joint_states"
