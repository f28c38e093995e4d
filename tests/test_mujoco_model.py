"""The MuJoCo model of an arm is the controller's Pinocchio model: M, bias, frame, coordinates."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from teleop.errors import RobotModelError
from teleop.plants.mujoco_model import ArmOptions, build_arm

ARMS = ["slave", "master", "panda", "ur5", "omni3", "kinova"]  # kinova: continuous joints


def _state(robot, rng):
    q = robot.configuration(rng.uniform(-1.0, 1.0, robot.nv))
    return q, rng.uniform(-1.0, 1.0, robot.nv)


def _forwarded(arm, robot, q, v):
    data = mujoco.MjData(arm.model)
    data.qpos[arm.qpos] = arm.A @ robot.angles(q) + arm.b
    data.qvel[arm.dofs] = arm.A @ v
    mujoco.mj_forward(arm.model, data)
    return data


@pytest.mark.parametrize("name", ARMS)
def test_mass_matrix_and_bias_forces_equal_pinocchios_crba_and_nle(name, request, rng):
    robot = request.getfixturevalue(name)
    arm = build_arm(robot)
    for _ in range(3):
        q, v = _state(robot, rng)
        data = _forwarded(arm, robot, q, v)
        M = np.zeros((arm.model.nv, arm.model.nv))
        mujoco.mj_fullM(arm.model, data, M)
        block = M[np.ix_(arm.dofs, arm.dofs)]
        state = robot.update(q, v)
        # Generalized forces map back with A^T (the same power), inertias as A^T M A.
        np.testing.assert_allclose(arm.A.T @ block @ arm.A, state.M, atol=1e-12)
        bias = arm.A.T @ data.qfrc_bias[arm.dofs]
        np.testing.assert_allclose(bias, state.C @ v + state.g, atol=1e-12)


@pytest.mark.parametrize("name", ARMS)
def test_frame_site_sits_at_pinocchios_frame_placement(name, request, rng):
    robot = request.getfixturevalue(name)
    arm = build_arm(robot)
    q, v = _state(robot, rng)
    data = _forwarded(arm, robot, q, v)
    own = robot.model.createData()  # an independent pass on the robot's model
    pin.framesForwardKinematics(robot.model, own, q)
    placement = own.oMf[robot.model.getFrameId(robot.frame)]
    np.testing.assert_allclose(data.site_xpos[arm.site], placement.translation, atol=1e-14)
    np.testing.assert_allclose(
        data.site_xmat[arm.site].reshape(3, 3), placement.rotation, atol=1e-14
    )


def test_locked_panda_fingers_are_no_joints_of_mujocos_model(panda):
    arm = build_arm(panda)
    names = [arm.model.joint(j).name for j in range(arm.model.njnt)]
    assert names == panda.joint_names
    assert arm.model.neq == 0 and arm.model.nu == 7


def test_limits_damping_and_effort_clamps_are_off(panda):
    model = build_arm(panda).model
    assert not model.jnt_limited.any() and not model.jnt_actfrclimited.any()
    assert not model.dof_damping.any() and not model.dof_frictionloss.any()
    assert not model.dof_armature.any() and not model.actuator_ctrllimited.any()


def test_omni_mimic_joint_merges_exactly_into_the_coaxial_joint(omni3, rng):
    arm = build_arm(omni3)
    assert arm.model.nq == 3 and arm.model.neq == 0  # the parallelogram joint is gone
    q, _ = _state(omni3, rng)
    qpos = arm.A @ q + arm.b
    # joint3's MuJoCo angle is the sum of the parallelogram's (-q2) and joint3's own
    names = [arm.model.joint(j).name for j in range(arm.model.njnt)]
    assert names == ["joint1", "joint2", "joint3"]
    np.testing.assert_allclose(qpos, [q[0], q[1], q[2] - q[1]])
    np.testing.assert_allclose(arm.A_pinv @ (qpos - arm.b), q, atol=1e-15)


def test_arm_without_collision_geometry_gets_a_sphere_at_its_frame(slave):
    arm = build_arm(slave, ArmOptions(collision_radius_m=0.02))
    assert arm.collision_sphere
    tip = arm.model.geom("teleop_tip")
    assert tip.size[0] == 0.02 and tip.conaffinity[0] == 0  # touches objects, not itself


def test_panda_keeps_its_collision_meshes_and_gets_no_sphere(panda):
    arm = build_arm(panda)
    assert not arm.collision_sphere
    assert (arm.model.geom_type == mujoco.mjtGeom.mjGEOM_MESH).sum() >= 8


def test_payload_adds_its_mass_to_the_plant_only(panda):
    plain, loaded = build_arm(panda), build_arm(panda, ArmOptions(payload_kg=0.5))
    extra = loaded.model.body_subtreemass[0] - plain.model.body_subtreemass[0]
    assert extra == pytest.approx(0.5, abs=1e-12)
    total = pin.computeTotalMass(panda.model)  # the controller's model is untouched
    assert plain.model.body_subtreemass[0] == pytest.approx(total, abs=1e-12)


def test_robot_without_urdf_source_is_refused(slave):
    bare = type(slave)(slave.model, slave.frame, "xy", name="bare")  # no source
    with pytest.raises(RobotModelError, match="URDF"):
        build_arm(bare)


_MIMIC_ARM = """<?xml version="1.0"?>
<robot name="mimic_arm">
  <link name="base"/>
  {links}
  <joint name="joint1" type="revolute"><parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-6" upper="6" effort="5" velocity="9"/>
  </joint>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 0 1"/><limit lower="-6" upper="6" effort="5" velocity="9"/>
  </joint>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 0 1"/><limit lower="-6" upper="6" effort="5" velocity="9"/>
    <mimic joint="joint2" multiplier="0.5" offset="0.1"/>
  </joint>
  <link name="ee"/>
  <joint name="ee_joint" type="fixed"><parent link="link3"/><child link="ee"/>
    <origin xyz="0.2 0 0"/></joint>
</robot>
"""
_LINK = """<link name="link{i}"><inertial><origin xyz="0.1 0 0"/><mass value="0.5"/>
    <inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>"""


@pytest.fixture(scope="module")
def mimic_arm(tmp_path_factory):
    path = tmp_path_factory.mktemp("urdf") / "mimic_arm.urdf"
    path.write_text(_MIMIC_ARM.format(links="\n  ".join(_LINK.format(i=i) for i in (1, 2, 3))))
    from teleop import Robot

    return Robot.from_urdf(path, frame="ee", task="xy", gravity=False)


def test_a_mimic_joint_that_cannot_merge_stays_an_equality_with_the_exact_map(mimic_arm, rng):
    arm = build_arm(mimic_arm)
    assert arm.model.neq == 1 and arm.model.eq_solref[0][0] == pytest.approx(0.002)
    np.testing.assert_allclose(arm.A, [[1.0, 0.0], [0.0, 1.0], [0.0, 0.5]])
    np.testing.assert_allclose(arm.b, [0.0, 0.0, 0.1])
    q, v = _state(mimic_arm, rng)
    data = _forwarded(arm, mimic_arm, q, v)
    M = np.zeros((3, 3))
    mujoco.mj_fullM(arm.model, data, M)
    state = mimic_arm.update(q, v)
    np.testing.assert_allclose(arm.A.T @ M @ arm.A, state.M, atol=1e-12)
    np.testing.assert_allclose(arm.A.T @ data.qfrc_bias, state.C @ v + state.g, atol=1e-12)


def test_collada_collision_meshes_are_dropped_and_the_arm_gets_the_sphere(kinova):
    arm = build_arm(kinova)  # kinova's collision meshes are .dae: MuJoCo has no decoder
    assert arm.collision_sphere and arm.model.nmesh == 0
    assert arm.model.nq == kinova.nv == 6 and kinova.nq == 9  # continuous joints: one angle
