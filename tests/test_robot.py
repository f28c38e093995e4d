"""Robot: Pinocchio identities and finite differences on four arms."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

ARMS = ["master", "slave", "panda", "ur5", "omni3", "kinova"]
H = 1e-6


@pytest.fixture(params=ARMS)
def arm(request):
    return request.getfixturevalue(request.param)


def random_state(robot, rng):
    q = pin.randomConfiguration(robot.model, -np.ones(robot.nq), np.ones(robot.nq))
    lower, upper = robot.limits.lower, robot.limits.upper
    q = np.clip(q, np.maximum(lower, -1.5), np.minimum(upper, 1.5))
    return q, rng.normal(size=robot.nv)


def test_mdot_equals_c_plus_ct_by_finite_differences(arm, rng):
    for _ in range(5):
        q, v = random_state(arm, rng)
        mdot = arm.mass_matrix(arm.integrate(q, v, H)) - arm.mass_matrix(arm.integrate(q, v, -H))
        mdot /= 2 * H
        c = arm.coriolis_matrix(q, v)
        np.testing.assert_allclose(mdot, c + c.T, atol=1e-7 * max(1, np.abs(mdot).max()))


def test_coriolis_times_v_is_rnea_difference(arm, rng):
    tw = arm.twin
    model = arm.dynamics_model
    data = model.createData()
    for _ in range(5):
        q, v = random_state(arm, rng)
        qe, ve = (q, v) if tw is None else (tw.q(q), tw.v(v))
        zero = np.zeros(model.nv)
        diff = pin.rnea(model, data, qe, ve, zero) - pin.rnea(model, data, qe, zero, zero)
        if tw is not None:
            diff = tw.G.T @ diff
        np.testing.assert_allclose(arm.coriolis_matrix(q, v) @ v, diff, atol=1e-10)


def test_jacobian_matches_finite_differences_of_x(arm, rng):
    q, _ = random_state(arm, rng)
    cols = []
    for k in range(arm.nv):
        dv = np.zeros(arm.nv)
        dv[k] = 1.0
        xp = arm.task_position(arm.integrate(q, dv, H))
        xm = arm.task_position(arm.integrate(q, dv, -H))
        cols.append((xp - xm) / (2 * H))
    np.testing.assert_allclose(arm.task_jacobian(q), np.column_stack(cols), atol=1e-8)


def test_jacobian_dot_matches_finite_differences_along_v(arm, rng):
    for _ in range(3):
        q, v = random_state(arm, rng)
        jp = arm.task_jacobian(arm.integrate(q, v, H))
        jm = arm.task_jacobian(arm.integrate(q, v, -H))
        np.testing.assert_allclose(arm.task_jacobian_dot(q, v), (jp - jm) / (2 * H), atol=1e-7)


def test_forward_dynamics_inverts_the_equation_of_motion(arm, rng):
    q, v = random_state(arm, rng)
    tau = rng.normal(size=arm.nv)
    qdd = arm.forward_dynamics(q, v, tau)
    st = arm.update(q, v)
    np.testing.assert_allclose(st.M @ qdd + st.C @ v + st.g, tau, atol=1e-9)


def test_update_agrees_with_the_single_getters(arm, rng):
    q, v = random_state(arm, rng)
    st = arm.update(q, v)
    np.testing.assert_array_equal(st.M, arm.mass_matrix(q))
    np.testing.assert_array_equal(st.x, arm.task_position(q))
    np.testing.assert_allclose(st.xdot, st.J @ v)
    np.testing.assert_allclose(st.g, arm.gravity(q))


def test_mass_matrix_is_symmetric_positive_definite(arm, rng):
    q, _ = random_state(arm, rng)
    m = arm.mass_matrix(q)
    np.testing.assert_array_equal(m, m.T)
    assert np.linalg.eigvalsh(m).min() > 0


def test_gravity_is_the_gradient_of_potential_energy(panda, rng):
    q, _ = random_state(panda, rng)
    grad = []
    for k in range(panda.nv):
        dv = np.zeros(panda.nv)
        dv[k] = 1.0
        ep = panda.potential_energy(panda.integrate(q, dv, H))
        em = panda.potential_energy(panda.integrate(q, dv, -H))
        grad.append((ep - em) / (2 * H))
    np.testing.assert_allclose(panda.gravity(q), grad, atol=1e-6)


def test_update_gives_the_potential_energy_of_the_centre_of_mass(arm, rng):
    q, v = random_state(arm, rng)
    assert np.isclose(arm.update(q, v).potential_energy, arm.potential_energy(q), atol=1e-12)


def test_panda_fingers_are_locked_by_default(panda):
    assert panda.nv == 7
    assert not any("finger" in n for n in panda.joint_names)


def test_task_kinematics_matches_update(arm, rng):
    q, v = random_state(arm, rng)
    x, xdot, J, _ = arm.task_kinematics(q, v)
    st = arm.update(q, v)
    np.testing.assert_allclose(x, st.x)
    np.testing.assert_allclose(J, st.J)
    np.testing.assert_allclose(xdot, st.xdot)


def test_limits_come_from_the_urdf(master, ur5):
    np.testing.assert_allclose(master.limits.effort, [2.2, 2.2])
    np.testing.assert_allclose(master.limits.lower, [-2.0, -3.2])
    assert np.all(np.isfinite(ur5.limits.effort))


def test_continuous_joints_use_angles(kinova, rng):
    assert kinova.nq == 9 and kinova.nv == 6
    theta = rng.uniform(-1.0, 1.0, 6)
    q = kinova.configuration(theta)
    np.testing.assert_allclose(kinova.angles(q), theta, atol=1e-12)
    assert np.all(np.isinf(kinova.limits.lower[[0, 1]]))  # joint 1 is continuous


def test_pose_jacobian_matches_finite_differences_on_so3(panda_pose, rng):
    arm = panda_pose
    q, _ = random_state(arm, rng)
    st = arm.update(q)
    assert st.J.shape == (6, 7) and st.R is not None
    for k in range(arm.nv):
        dv = np.zeros(arm.nv)
        dv[k] = 1.0
        p, m = arm.update(arm.integrate(q, dv, H)), arm.update(arm.integrate(q, dv, -H))
        np.testing.assert_allclose(st.J[:3, k], (p.x - m.x) / (2 * H), atol=1e-8)
        omega = pin.log3(p.R @ m.R.T) / (2 * H)  # world-frame angular velocity
        np.testing.assert_allclose(st.J[3:, k], omega, atol=1e-7)


def test_pose_jacobian_dot_matches_finite_differences(panda_pose, rng):
    arm = panda_pose
    q, v = random_state(arm, rng)
    jp = arm.task_jacobian(arm.integrate(q, v, H))
    jm = arm.task_jacobian(arm.integrate(q, v, -H))
    np.testing.assert_allclose(arm.task_jacobian_dot(q, v), (jp - jm) / (2 * H), atol=1e-7)
