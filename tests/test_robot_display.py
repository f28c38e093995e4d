"""Display models: the URDF's full model posed from a robot's q (locked joints, mimics)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from teleop import Robot
from teleop.errors import RobotModelError
from teleop.viz.robot_display import display_models, display_q


def test_the_full_model_holds_the_mimic_joint_posed_by_its_multiplier(master):
    full, visual = display_models(master)
    assert full.nq == 3 and master.nq == 2
    assert visual.ngeoms > 0
    q = np.array([0.3, -0.8])
    shown = display_q(master, q)
    idx = {name: full.joints[full.getJointId(name)].idx_q for name in full.names[1:]}
    assert shown[idx["joint2"]] == 0.3 and shown[idx["joint3"]] == -0.8
    assert shown[idx["parallelogram"]] == pytest.approx(-0.3)


def test_the_displayed_end_effector_is_where_the_robot_puts_it(master, rng):
    full, _ = display_models(master)
    data = full.createData()
    for _ in range(5):
        q = rng.uniform(-1.0, 1.0, master.nq)
        pin.framesForwardKinematics(full, data, display_q(master, q))
        x = data.oMf[full.getFrameId("ee")].translation[:2]
        np.testing.assert_allclose(x, master.task_position(q), atol=1e-12)


def test_locked_joints_are_shown_at_rest(tmp_path):
    robot = Robot.from_urdf("planar_3r", frame="ee", task="xy", locked_joints=["joint3"])
    full, _ = display_models(robot)
    shown = display_q(robot, np.array([0.4, 0.5]))
    joint3 = full.joints[full.getJointId("joint3")]
    assert full.nq == 3 and shown[joint3.idx_q] == 0.0


def test_the_models_are_built_once_per_robot(slave):
    assert display_models(slave)[0] is display_models(slave)[0]


def test_a_robot_without_a_urdf_has_no_visuals(slave):
    bare = Robot(slave.model, "ee", "xy")
    with pytest.raises(RobotModelError, match="no URDF source"):
        display_models(bare)
