"""Physical checks on loading a URDF: hostile files refused in one line, legitimate ones load."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from teleop import Robot
from teleop.errors import RobotModelError, TeleopError

ARM = """<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  {world}
  <link name="l1">
    <inertial><origin xyz="0.1 0 0"/><mass value="{m1}"/>
      <inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="{ixy}" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.1 0 0"/><mass value="{m2}"/>
      <inertia ixx="{i2}" iyy="{i2}" izz="{i2}" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="ee"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>{mimic}</joint>
  <joint name="ee_joint" type="fixed"><parent link="l2"/><child link="ee"/>
    <origin xyz="0.2 0 0"/></joint>
</robot>
"""
DEFAULTS = dict(m1="1", m2="1", ixx="0.01", iyy="0.01", izz="0.01", ixy="0", i2="0.01")
DEFAULTS.update(world="", mimic="")


def base_joint(kind: str) -> str:
    axis = '<axis xyz="0 0 1"/>' if kind == "planar" else ""
    return (
        f'<link name="world"/><joint name="{kind}_base" type="{kind}">'
        f'<parent link="world"/><child link="base"/>{axis}</joint>'
    )


# name: (template fields, words the message must hold)
HOSTILE = {
    "nan_mass": (dict(m1="nan"), ["'l1'", "mass", "nan"]),
    "inf_mass": (dict(m2="inf"), ["'l2'", "mass", "inf"]),
    "nan_inertia": (dict(izz="NaN"), ["'l1'", "izz"]),
    "inf_inertia": (dict(ixy="-inf"), ["'l1'", "ixy"]),
    "negative_mass": (dict(m2="-0.5"), ["'l2'", "mass", "-0.5"]),
    "negative_principal_inertia": (dict(ixx="-0.01"), ["'l1'", "negative principal inertia"]),
    "indefinite_products": (dict(ixy="0.05"), ["'l1'", "negative principal inertia"]),
    "triangle_violation": (dict(ixx="0.001", iyy="0.001"), ["'l1'", "triangle inequality"]),
    "zero_mass_last_link": (dict(m2="0", i2="0"), ["'j2'", "'l2'", "moves no mass"]),
    "zero_mass_last_link_with_inertia": (dict(m2="0"), ["'j2'", "'l2'", "moves no mass"]),
    "mimic_of_missing_joint": (dict(mimic='<mimic joint="nope"/>'), ["'j2'", "'nope'", "'j1'"]),
    "mimic_of_itself": (dict(mimic='<mimic joint="j2"/>'), ["'j2'", "not a joint"]),
    "mimic_of_a_fixed_joint": (dict(mimic='<mimic joint="ee_joint"/>'), ["'j2'", "'ee_joint'"]),
    "floating_base": (dict(world=base_joint("floating")), ["'floating_base'", "fixed joint"]),
    "planar_base": (dict(world=base_joint("planar")), ["'planar_base'", "fixed joint"]),
    "nan_joint_origin": (dict(mimic='<origin xyz="nan 0 0"/>'), ["'j2'", "xyz"]),
    "unreadable_number": (dict(m1="1_000"), ["mass", "1_000"]),
}


def write(tmp_path, name: str = "arm", **fields) -> str:
    path = tmp_path / f"{name}.urdf"
    path.write_text(ARM.format(**{**DEFAULTS, **fields}))
    return str(path)


@pytest.mark.parametrize("case", list(HOSTILE))
def test_a_physically_invalid_urdf_is_refused_naming_the_link_or_joint(case, tmp_path, capfd):
    fields, words = HOSTILE[case]
    with pytest.raises(RobotModelError) as err:
        Robot.from_urdf(write(tmp_path, case, **fields), frame="ee", task="xy")
    message = str(err.value)
    assert "\n" not in message
    for word in words:
        assert word in message, f"{case}: {word!r} not in {message!r}"
    captured = capfd.readouterr()
    assert "urdf_parser" not in captured.err and "Error:" not in captured.err


def test_the_valid_template_loads(tmp_path):
    robot = Robot.from_urdf(write(tmp_path), frame="ee", task="xy")
    assert robot.nv == 2
    assert np.linalg.eigvalsh(robot.mass_matrix(np.zeros(2))).min() > 0


def test_a_massless_intermediate_link_between_two_joints_loads(tmp_path):
    robot = Robot.from_urdf(write(tmp_path, m1="0", ixx="0", iyy="0", izz="0"), frame="ee")
    assert np.linalg.eigvalsh(robot.mass_matrix(np.array([0.0, 0.5]))).min() > 0


def test_a_massless_last_link_is_fine_when_its_joint_is_locked(tmp_path):
    robot = Robot.from_urdf(write(tmp_path, m2="0", i2="0"), frame="l1", task="xy")
    assert robot.joint_names == ["j1"]


def test_point_masses_and_thin_rods_are_limits_that_pass(tmp_path):
    Robot.from_urdf(write(tmp_path, ixx="0", iyy="0", izz="0"), frame="ee")
    Robot.from_urdf(write(tmp_path, ixx="0", iyy="0.01", izz="0.01"), frame="ee")


@pytest.mark.parametrize("name", ["phantom_omni_2dof", "phantom_omni_3dof", "planar_3r"])
def test_the_shipped_urdfs_with_their_massless_elbow_and_ee_pass(name):
    robot = Robot.from_urdf(name, frame="ee", task="xy")
    assert robot.nv in (2, 3)


def test_an_error_urdfdom_prints_becomes_a_teleop_error(tmp_path, capfd):
    from teleop.robot.urdf_loading import urdfdom_messages

    with pytest.raises(RobotModelError, match="cannot be read: something broke"):
        with urdfdom_messages("x.urdf"):
            import os

            os.write(2, b"Error:   something broke\n         at line 1 in link.cpp\n")
    assert "link.cpp" not in capfd.readouterr().err


def run_inspect(path: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "teleop", "inspect", path],
        capture_output=True,
        text=True,
        timeout=120,
    )


CLI_CASES = ["nan_mass", "inf_inertia", "triangle_violation", "zero_mass_last_link", "planar_base"]


@pytest.mark.parametrize("case", CLI_CASES)
def test_inspect_refuses_a_hostile_urdf_in_one_line_with_exit_2(case, tmp_path):
    fields, words = HOSTILE[case]
    proc = run_inspect(write(tmp_path, case, **fields))
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert "urdf_parser" not in proc.stderr and "link.cpp" not in proc.stderr
    assert words[0] in lines[0]
    assert proc.stdout == ""


def test_errors_are_teleop_errors():
    assert issubclass(RobotModelError, TeleopError)


def test_locking_a_mimicked_joint_locks_its_mimic_too():
    robot = Robot.from_urdf("phantom_omni_3dof", frame="ee", task="xyz", locked_joints=["joint2"])
    assert robot.joint_names == ["joint1", "joint3"]
    assert robot.twin is None


def test_a_frame_no_joint_moves_is_refused_with_the_frames_that_move(tmp_path):
    with pytest.raises(RobotModelError, match=r"no joint .* moves frame 'base'.*'l1'"):
        Robot.from_urdf(write(tmp_path), frame="base", task="xy")
