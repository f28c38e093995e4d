"""The MuJoCo plant moves like the Pinocchio plant without contacts, and feels its contacts."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from test_mujoco_model import mimic_arm  # noqa: F401 (a fixture)

from teleop.plants.mujoco_model import ArmOptions
from teleop.plants.mujoco_plant import MujocoPlant
from teleop.plants.objects import SceneObject
from teleop.plants.pinocchio_plant import INTEGRATORS
from teleop.plants.plant import ExternalLoad

H = 1e-3


def _start(robot, rng):
    return robot.configuration(rng.uniform(-0.5, 0.5, robot.nv)), rng.uniform(-0.3, 0.3, robot.nv)


@pytest.mark.parametrize("integrator", ["rk4", "semi_implicit"])
@pytest.mark.parametrize("name", ["slave", "panda", "ur5", "omni3", "kinova"])
def test_free_motion_under_a_held_torque_agrees_with_the_pinocchio_plant(
    name, integrator, request, rng
):
    robot = request.getfixturevalue(name)
    plant = MujocoPlant(robot, ArmOptions(timestep_s=H, integrator=integrator))
    reference = INTEGRATORS[integrator](robot)
    q0, v0 = _start(robot, rng)
    state = robot.update(q0)
    tau = state.g + state.M @ rng.uniform(-1.0, 1.0, robot.nv)  # about 1 rad/s^2 at the start
    plant.reset(q0, v0)
    reference.reset(q0, v0)
    works, ref_works = np.zeros(2), np.zeros(2)
    for k in range(2000):  # 2 s
        step = plant.step(k * H, tau, H)
        ref = reference.step(k * H, tau, H)
        works += step.W_control, step.W_external
        ref_works += ref.W_control, ref.W_external
    np.testing.assert_allclose(robot.angles(plant.q), robot.angles(reference.q), atol=1e-6)
    np.testing.assert_allclose(plant.v, reference.v, atol=1e-5)
    np.testing.assert_allclose(works, ref_works, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("name", ["panda", "ur5", "omni3"])
def test_energies_from_mujoco_equal_pinocchios(name, request, rng):
    robot = request.getfixturevalue(name)
    plant = MujocoPlant(robot)
    q, v = _start(robot, rng)
    plant.reset(q, v)
    energy, state = plant.energy(), robot.update(q, v)
    assert energy.kinetic == pytest.approx(state.kinetic_energy, abs=1e-12)
    assert energy.potential == pytest.approx(state.potential_energy, abs=1e-12)


def test_reset_then_read_returns_the_state_in_the_controllers_coordinates(omni3, rng):
    plant = MujocoPlant(omni3)
    q, v = _start(omni3, rng)
    plant.reset(q, v)
    np.testing.assert_allclose(plant.q, q, atol=1e-15)
    np.testing.assert_allclose(plant.v, v, atol=1e-15)


def test_hand_force_is_felt_at_every_rk4_stage_like_the_pinocchio_plant(omni3, rng):
    def spring(t, kin):  # a hand pulling the tip towards a point moving in time
        target = np.array([0.02 * np.sin(3.0 * t), 0.1, -0.1])
        f = 40.0 * (target - kin.x) - 2.0 * kin.xdot
        return ExternalLoad(kin.J.T @ f, None)

    plant = MujocoPlant(omni3, external=spring)
    reference = INTEGRATORS["rk4"](omni3, external=spring)
    q0, v0 = _start(omni3, rng)
    plant.reset(q0, v0)
    reference.reset(q0, v0)
    for k in range(1000):
        step, ref = plant.step(k * H, np.zeros(3), H), reference.step(k * H, np.zeros(3), H)
    np.testing.assert_allclose(plant.q, reference.q, atol=1e-9)
    assert step.W_external == pytest.approx(ref.W_external, rel=1e-6)


def test_rk4_energy_balance_closes_without_contacts(ur5, rng):
    plant = MujocoPlant(ur5)
    plant.reset(*_start(ur5, rng))
    start = sum(plant.energy())
    work = sum(sum(plant.step(k * H, np.full(6, 0.2), H)[2:]) for k in range(1000))
    assert sum(plant.energy()) - start == pytest.approx(work, abs=1e-6 * (1 + abs(work)))


# ------------------------------------------------------------------ contacts
def _box_in_the_way(slave, integrator="rk4"):
    box = SceneObject(
        "box", size=(0.06, 0.06, 0.06), pos=(0.36, 0.046, 0.0), mass_kg=0.1, name="box"
    )
    plant = MujocoPlant(slave, ArmOptions(integrator=integrator, objects=(box,)))
    plant.reset(np.zeros(3), np.array([0.1, 0.0, 0.0]))  # swinging towards the box
    return plant


def _jacobian_transpose_of_contacts(plant):
    """sum_i J_i(p_i)^T F_i over the arm's contacts, from mj_jac at each contact point."""
    model, data, arm = plant.arm.model, plant.data, plant.arm
    tau, local = np.zeros(model.nv), np.zeros(6)
    jacp = np.zeros((3, model.nv))
    for i in range(data.ncon):
        contact = data.contact[i]
        bodies = model.geom_bodyid[[contact.geom1, contact.geom2]]
        on_arm = np.isin(bodies, arm.arm_bodies)
        if on_arm.sum() != 1:
            continue
        mujoco.mj_contactForce(model, data, i, local)
        force = contact.frame.reshape(3, 3).T @ local[:3] * (1.0 if on_arm[1] else -1.0)
        mujoco.mj_jac(model, data, jacp, None, contact.pos, bodies[on_arm][0])
        tau += jacp.T @ force
    return arm.A.T @ tau[arm.dofs]


# RK4 integrates the works with the states; the semi-implicit step is first order
@pytest.mark.parametrize(("integrator", "balance"), [("rk4", 1e-6), ("semi_implicit", 2e-3)])
def test_pushing_a_loose_box_moves_it_and_the_contact_torque_is_j_transpose_f(
    slave, integrator, balance
):
    plant = _box_in_the_way(slave, integrator)
    start = plant.body_position("box")
    touching, energy0, works = 0, sum(plant.energy()), 0.0
    for k in range(500):
        step = plant.step(k * H, np.array([0.3, 0.0, 0.0]), H)
        works += step.W_control + step.W_external
        load = plant.load((k + 1) * H, slave.task_kinematics(plant.q, plant.v))
        if plant.data.ncon:
            touching += 1
            np.testing.assert_allclose(load.tau, _jacobian_transpose_of_contacts(plant), atol=1e-12)
            assert np.linalg.norm(load.f) > 0
    assert touching >= 10
    assert plant.body_position("box")[1] - start[1] > 0.003  # pushed along +y
    # arm energy: the control work plus the (negative) work of the box on the arm
    assert sum(plant.energy()) - energy0 == pytest.approx(works, rel=balance)


def test_euler_step_works_are_h_tau_mean_velocity_with_the_contact_torque_it_feels(slave):
    plant, tau, h = _box_in_the_way(slave, "semi_implicit"), np.array([0.3, 0.0, 0.0]), H
    plant.step(0.0, tau, h)  # from now on the same torque is held: load() is the step's
    touching = 0
    for k in range(1, 400):
        v0 = plant.v
        load = plant.load(k * h, slave.task_kinematics(plant.q, v0))
        step = plant.step(k * h, tau, h)
        mean = 0.5 * (v0 + step.v)
        assert step.W_control == pytest.approx(h * tau @ mean, rel=1e-13, abs=1e-18)
        assert step.W_external == pytest.approx(h * load.tau @ mean, rel=1e-12, abs=1e-18)
        touching += bool(np.any(load.tau))
    assert touching >= 10


def test_an_arm_touches_an_object_with_the_larger_friction_its_own_default_1(slave):
    box = SceneObject("box", size=(0.06,) * 3, pos=(0.36, 0.046, 0.0), friction=(0.5, 0.002, 0.0))
    plant = MujocoPlant(slave, ArmOptions(objects=(box,)))
    plant.reset(np.zeros(3), np.array([0.1, 0.0, 0.0]))  # swinging towards the box
    for k in range(300):
        plant.step(k * H, np.array([0.3, 0.0, 0.0]), H)
        if plant.data.ncon:
            break
    assert plant.data.ncon, "the tip never reached the box"
    # per coefficient the larger of the two geoms': the tip sphere keeps (1, 0.005, 0.0001)
    np.testing.assert_array_equal(plant.data.contact.friction[:, :3], [[1.0, 1.0, 0.005]])


def test_a_sphere_dropped_on_a_plane_comes_to_rest_on_it_with_weight_as_contact_force(panda):
    floor = SceneObject("plane", pos=(0.0, 0.0, 0.0))
    ball = SceneObject("sphere", size=(0.05,), pos=(1.5, 0.0, 0.3), mass_kg=0.2, name="ball")
    plant = MujocoPlant(panda, ArmOptions(objects=(floor, ball)))
    plant.reset(panda.neutral(), np.zeros(7))
    for k in range(1500):
        hold = panda.update(plant.q, plant.v).g  # gravity compensation keeps the arm still
        plant.step(k * H, hold, H)
    model, data = plant.arm.model, plant.data
    assert plant.body_position("ball")[2] == pytest.approx(0.05, abs=1e-3)
    forces, normal = np.zeros(6), 0.0
    for i in range(data.ncon):
        mujoco.mj_contactForce(model, data, i, forces)
        normal += forces[0]
    assert normal == pytest.approx(0.2 * 9.81, rel=1e-3)
    kin = panda.task_kinematics(plant.q, plant.v)
    np.testing.assert_array_equal(plant.load(0.0, kin).tau, 0.0)  # the ball does not touch the arm


def test_the_arms_energy_leaves_out_the_loose_objects(panda, rng):
    ball = SceneObject("sphere", size=(0.05,), pos=(1.5, 0.0, 0.3), mass_kg=0.2, name="ball")
    plant = MujocoPlant(panda, ArmOptions(objects=(ball,)))
    q, v = _start(panda, rng)
    plant.reset(q, v)
    for k in range(200):  # the ball falls freely, the arm moves under its own weight
        plant.step(k * H, np.zeros(7), H)
    assert plant.data.qvel[-6:].any()  # the ball moves: its energy is in MuJoCo's total
    energy, state = plant.energy(), panda.update(plant.q, plant.v)
    assert energy.kinetic == pytest.approx(state.kinetic_energy, abs=1e-12)
    assert energy.potential == pytest.approx(state.potential_energy, abs=1e-12)


def test_a_soft_mimic_equality_keeps_the_coupling_to_about_1e_4_rad(request, rng):
    robot = request.getfixturevalue("mimic_arm")
    plant, reference = MujocoPlant(robot), INTEGRATORS["rk4"](robot)
    q0, v0 = _start(robot, rng)
    plant.reset(q0, v0)
    reference.reset(q0, v0)
    tau = np.array([0.05, -0.03])
    worst = 0.0
    for k in range(500):
        plant.step(k * H, tau, H)
        reference.step(k * H, tau, H)
        qpos = plant.data.qpos
        worst = max(worst, abs(qpos[2] - (0.5 * qpos[1] + 0.1)))
    assert worst < 5e-4  # [rad]: the equality is a stiff spring, not a hard constraint
    np.testing.assert_allclose(plant.q, reference.q, atol=2e-3)
