"""Bad input on the command line, one case per class: exit 2, one line, nothing written.

Every case runs ``teleop`` from a fresh folder that also holds the case's files; the
whole folder (the current folder, ``--out`` and the inputs) is hashed before and after.
"""

from __future__ import annotations

import json
import math
import tomllib

import pytest
import tomli_w
from cli_helpers import assert_refused

from teleop.catalog import shipped_configs

PAPER = tomllib.loads(shipped_configs()["paper"].read_text())
RUN = ["--duration", "0.05", "--no-plots"]


@pytest.fixture
def teleop(tmp_path, monkeypatch, capsys):
    """Run the CLI from tmp_path; one line naming the problem, exit 2, nothing written."""
    monkeypatch.chdir(tmp_path)
    return lambda args: assert_refused(args, capsys, tmp_path, "")


def paper_with(**changes) -> dict:
    """The paper config with top-level keys or ``section.key`` entries replaced."""
    raw = json.loads(json.dumps(PAPER))
    for key, value in changes.items():
        section, _, name = key.partition("__")
        if name:
            raw.setdefault(section, {})[name] = value
        else:
            raw[section] = value
    return raw


WALL = PAPER["walls"][0]
CONFIG_CASES = {
    "duration-text": (paper_with(duration_s="ten"), "duration_s must be a number, got 'ten'"),
    "duration-zero": (paper_with(duration_s=0.0), "duration_s must be > 0"),
    "duration-negative": (paper_with(duration_s=-1.0), "duration_s must be > 0"),
    "duration-nan": (paper_with(duration_s=math.nan), "duration_s must be a finite number"),
    "duration-inf": (paper_with(duration_s=math.inf), "duration_s must be a finite number"),
    "duration-huge": (paper_with(duration_s=1e6), "duration_s must be <= 3600"),
    "rate-zero": (paper_with(control_rate_hz=0.0), "control_rate_hz must be > 0"),
    "rate-negative": (paper_with(control_rate_hz=-100.0), "control_rate_hz must be > 0"),
    "rate-nan": (paper_with(physics_rate_hz=math.nan), "physics_rate_hz must be a finite"),
    "rate-not-multiple": (paper_with(physics_rate_hz=1500.0), "whole multiple"),
    "tank-initial-above-max": (
        paper_with(link={"passivity": "tank", "tank": {"initial_J": 0.1}}),
        "link.tank.initial_J must not exceed max_J = 0.05, got 0.1",
    ),
    "null-tank-initial-above-max": (
        paper_with(null_space__passivity="tank", null_space__tank_initial_J=0.5),
        "null_space.tank_initial_J must not exceed tank_max_J = 0.1, got 0.5",
    ),
    "site-rate-not-divisor": (
        paper_with(link={"slave_control_rate_hz": 300.0}),
        "link.slave_control_rate_hz = 300 must divide control_rate_hz = 1000",
    ),
    "energy-limit-zero": (paper_with(energy_limit_J=0.0), "energy_limit_J must be > 0"),
    "bool-string": (paper_with(saturate_torques="false"), "must be true or false, got 'false'"),
    "gravity-string": (paper_with(master__gravity="no"), "master.gravity must be true or false"),
    "observer-int-bool": (paper_with(observer__enabled=1), "observer.enabled must be true or"),
    "singular-negative": (paper_with(singular_threshold=-1.0), "singular_threshold must be >="),
    "mode-unknown": (paper_with(mode="inverse"), "mode must be one of 'paper', 'consistent'"),
    "integrator-unknown": (paper_with(integrator="euler"), "integrator must be one of 'rk4'"),
    "name-parent": (paper_with(name="../../x"), "name must be a plain file name"),
    "name-absolute": (paper_with(name="/tmp/x"), "name must be a plain file name"),
    "name-slash": (paper_with(name="a/b"), "name must be a plain file name"),
    "kp-negative": (paper_with(shape__kp=[7.5, -5.0]), "shape.kp[1] must be >= 0, got -5.0"),
    "kv-nan": (paper_with(shape__kv=[math.nan, 1.0]), "shape.kv[0] must be a finite number"),
    "kp-wrong-length": (paper_with(shape__kp=[1.0, 2.0, 3.0]), "shape.kp must have 2 entries"),
    "kp-string": (paper_with(shape__kp="high"), "shape.kp must be a number, got 'high'"),
    "null-gain-negative": (paper_with(null_space__gain=-2.0), "null_space.gain must be >= 0"),
    "observer-kf-length": (paper_with(observer__kf=[1.0, 2.0, 3.0]), "observer.kf must have 2"),
    "q0-nan": (paper_with(master__q0=[0.26, math.nan]), "master.q0[1] must be a finite number"),
    "q0-length": (paper_with(slave__q0=[1.0, 1.0]), "slave.q0 has 2 entries, expected nq = 3"),
    "q0-outside-limits": (paper_with(master__q0=[2.5, 0.0]), "outside the joint limits"),
    "q0-text": (paper_with(master__q0="zero"), "master.q0 must be a list, got 'zero'"),
    "rpy-two": (paper_with(mapping__rotation_rpy=[0.0, 0.0]), "rotation_rpy must have 3"),
    "scale-nan": (paper_with(mapping__scale=math.nan), "mapping.scale must be a finite"),
    "scale-zero": (paper_with(mapping__scale=0.0), "mapping.scale must be > 0"),
    "anchoring-unknown": (paper_with(mapping__anchoring="float"), "mapping.anchoring must be"),
    "offset-length": (paper_with(mapping__offset=[0.0]), "mapping.offset must have 2 entries"),
    "base-two": (paper_with(slave__base_xyz=[0.0, 0.0]), "slave.base_xyz must have 3 entries"),
    "axes-unknown": (paper_with(task={"axes": "xq"}), "task.axes must be one of"),
    "clutch-single": (paper_with(operator__clutch=[[0.2]]), "operator.clutch[0] must have 2"),
    "clutch-backwards": (paper_with(operator__clutch=[[2.0, 1.0]]), "must release after"),
    "waypoint-nan": (
        paper_with(operator__waypoints=[[0.0, "start"], [1.0, math.nan, 0.0]]),
        "operator.waypoints[1][1] must be a finite number, got nan",
    ),
    "waypoint-dimension": (
        paper_with(operator__waypoints=[[0.0, "start"], [1.0, 0.1, 0.2, 0.3]]),
        "operator.waypoints[1] must be [t_s, 'start'] or [t_s, x_0 .. x_1]",
    ),
    "waypoint-time-order": (
        paper_with(operator__waypoints=[[2.0, "start"], [1.0, 0.0, 0.0]]),
        "operator.waypoints must have increasing times",
    ),
    "waypoint-word": (
        paper_with(operator__waypoints=[[0.0, "begin"]]),
        "operator.waypoints[0][1] must be a finite number, got 'begin'",
    ),
    "origin-unknown": (paper_with(operator__origin="center"), "operator.origin must be one of"),
    "operator-stiffness-negative": (
        paper_with(operator__stiffness=[-60.0, 60.0]),
        "operator.stiffness[0] must be >= 0",
    ),
    "wall-point-nan": (
        paper_with(walls=[{**WALL, "faces": [{"point": [math.nan, 0.0], "normal": [1.0, 0.0]}]}]),
        "walls[0].faces[0].point[0] must be a finite number",
    ),
    "wall-normal-nan": (
        paper_with(walls=[{**WALL, "faces": [{"point": [0.0, 0.0], "normal": [math.nan, 1.0]}]}]),
        "walls[0].faces[0].normal[0] must be a finite number",
    ),
    "wall-normal-zero": (
        paper_with(walls=[{**WALL, "faces": [{"point": [0.0, 0.0], "normal": [0.0, 0.0]}]}]),
        "walls[0].faces[0].normal must not be zero",
    ),
    "wall-stiffness-negative": (
        paper_with(walls=[{**WALL, "stiffness": [-15.0, 15.0]}]),
        "walls[0].stiffness[0] must be >= 0, got -15.0",
    ),
    "wall-3d-in-2d": (
        paper_with(walls=[{**WALL, "faces": [{"point": [0, 0, 0], "normal": [1, 0, 0]}]}]),
        "walls[0].faces[0].point must have 2 entries",
    ),
    "wall-no-faces": (paper_with(walls=[{**WALL, "faces": []}]), "walls[0].faces must have at"),
    "wall-unknown-key": (paper_with(walls=[{**WALL, "color": "red"}]), "unknown key 'color'"),
    "task-type-unknown": (
        paper_with(null_space__tasks=[{"type": "spin"}]),
        "null_space.tasks[0].type must be one of 'joint_difference'",
    ),
    "task-joint-out-of-range": (
        paper_with(null_space__tasks=[{"type": "joint_difference", "joints": [1, 7]}]),
        "null_space.tasks[0].joints must be slave joint indices 0 .. 2",
    ),
    "task-joint-float": (
        paper_with(null_space__tasks=[{"type": "joint_difference", "joints": [1.0, 2.0]}]),
        "null_space.tasks[0].joints[0] must be an integer",
    ),
    "task-q-ref-length": (
        paper_with(null_space__tasks=[{"type": "joint_reference", "q_ref": [0.0]}]),
        "null_space.tasks[0].q_ref must have 3 entries",
    ),
    "unknown-top-key": (paper_with(gains=1.0), "unknown key 'gains' in the config; valid keys"),
    "unknown-section-key": (paper_with(shape__ki=1.0), "unknown key 'ki' in [shape]"),
    "section-not-table": (paper_with(shape=3.0), "shape must be a table, got 3.0"),
    "urdf-missing": (paper_with(master__urdf="nope.urdf"), "not found"),
    "frame-missing": (paper_with(slave__frame="tool"), "frames:"),
    "urdf-empty": (paper_with(master__urdf=""), "master.urdf must not be empty"),
}


@pytest.mark.parametrize("case", list(CONFIG_CASES))
def test_a_bad_config_value_is_refused_in_one_line(teleop, tmp_path, case):
    raw, message = CONFIG_CASES[case]
    (tmp_path / "case.toml").write_text(tomli_w.dumps(raw))
    err = teleop(["run", "case.toml", "--out", "out", *RUN])
    assert message in err


def test_operator_csv_problems_are_refused(teleop, tmp_path):
    cases = {
        "ragged.csv": ("t,x,y\n0,0,0\n1,0.1\n", "line 3 has 2 fields, expected 3"),
        "infinite.csv": ("0,0,0\n1,inf,0\n", "line 2: every field must be a finite number"),
        "backwards.csv": ("1,0,0\n0,0,0\n", "line 2: times must increase"),
        "empty.csv": ("", "holds no rows"),
    }
    for name, (text, message) in cases.items():
        (tmp_path / name).write_text(text)
        raw = paper_with(operator__csv=str(tmp_path / name), operator__waypoints=None)
        del raw["operator"]["waypoints"]
        (tmp_path / "case.toml").write_text(tomli_w.dumps(raw))
        assert message in teleop(["run", "case.toml", "--out", "out", *RUN])
    raw["operator"]["csv"] = str(tmp_path / "missing.csv")
    (tmp_path / "case.toml").write_text(tomli_w.dumps(raw))
    assert "cannot read operator.csv" in teleop(["run", "case.toml", "--out", "out", *RUN])


@pytest.mark.parametrize(
    "args, message",
    [
        (["--duration", "ten"], "argument --duration: invalid float value: 'ten'"),
        (["--duration", "-1"], "duration_s must be > 0, got -1.0"),
        (["--duration", "nan"], "duration_s must be a finite number, got nan"),
        (["--duration", "1e6"], "duration_s must be <= 3600"),
        (["--control-rate", "0"], "control_rate_hz must be > 0, got 0.0 (in the changes to"),
        (["--control-rate", "inf"], "control_rate_hz must be a finite number"),
        (["--physics-rate", "1500"], "whole multiple of the control rate"),
        (["--mode", "inverse"], "argument --mode: invalid choice: 'inverse'"),
        (["--integrator", "euler"], "argument --integrator: invalid choice: 'euler'"),
        (["--set", "shape.kp=[-8.0,5.0]"], "shape.kp[0] must be >= 0, got -8.0"),
        (["--set", "shape.kq=1"], "no 'kq' in [shape]; valid keys: 'kp'"),
        (["--set", "saturate_torques=flase"], "saturate_torques must be true or false"),
        (["--set", "shape.kp"], "is not KEY=VALUE"),
        (["--set", "walls.4.stiffness=1.0"], "'4' is not an entry of walls"),
        (["--set", "name=../up"], "name must be a plain file name"),
        (["--master", "ur5"], "--master (a pair built from flags) cannot be given with CONFIG"),
        (["--bogus"], "unrecognized arguments: --bogus"),
    ],
)
def test_bad_run_flags_are_refused_in_one_line(teleop, args, message):
    err = teleop(["run", "paper", "--out", "out", *RUN, *args])
    assert message in err


def test_a_config_that_is_not_toml_is_refused(teleop, tmp_path):
    (tmp_path / "broken.toml").write_text("duration_s = = 3\n")
    assert "is not valid TOML" in teleop(["run", "broken.toml", "--out", "out", *RUN])
    (tmp_path / "binary.toml").write_bytes(b"\xff\xfe\x00")
    assert "is not valid TOML" in teleop(["run", "binary.toml", "--out", "out", *RUN])
    (tmp_path / "list.toml").write_text("[[master]]\nurdf = 'planar_3r'\n")
    assert "master must be a table" in teleop(["run", "list.toml", "--out", "out", *RUN])
