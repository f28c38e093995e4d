"""Robot: Pinocchio identities, finite differences and the single getters on six arms."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from teleop.errors import DimensionError, NonFiniteStateError, TeleopError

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


GETTERS = {
    "M": lambda arm, q, v: arm.mass_matrix(q),
    "C": lambda arm, q, v: arm.coriolis_matrix(q, v),
    "g": lambda arm, q, v: arm.gravity(q),
    "x": lambda arm, q, v: arm.task_position(q),
    "J": lambda arm, q, v: arm.task_jacobian(q),
    "Jdot": lambda arm, q, v: arm.task_jacobian_dot(q, v),
    "potential_energy": lambda arm, q, v: arm.potential_energy(q),
}


@pytest.mark.parametrize("field", list(GETTERS))
def test_each_single_getter_equals_the_field_of_update(arm, field, rng):
    for _ in range(3):
        q, v = random_state(arm, rng)
        want = getattr(arm.update(q, v), field)
        got = GETTERS[field](arm, q, v)
        assert np.shape(got) == np.shape(want)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12, err_msg=field)


def test_task_kinematics_equals_the_fields_of_update(arm, rng):
    q, v = random_state(arm, rng)
    x, xdot, J, R = arm.task_kinematics(q, v)
    st = arm.update(q, v)
    np.testing.assert_allclose(x, st.x, atol=1e-12)
    np.testing.assert_allclose(J, st.J, atol=1e-12)
    np.testing.assert_allclose(xdot, st.xdot, atol=1e-12)
    assert R is None and st.R is None


@pytest.mark.parametrize("name", ["slave", "panda", "ur5", "kinova"])
def test_forward_dynamics_equals_pinocchio_aba_without_mimics(name, request, rng):
    arm = request.getfixturevalue(name)  # ABA rejects mimic joints (master, omni3)
    assert arm.twin is None
    q, v = random_state(arm, rng)
    tau = rng.normal(size=arm.nv)
    aba = pin.aba(arm.model, arm.model.createData(), q, v, tau)
    np.testing.assert_allclose(arm.forward_dynamics(q, v, tau), aba, rtol=1e-9, atol=1e-9)


def test_mass_matrix_is_symmetric_positive_definite(arm, rng):
    q, _ = random_state(arm, rng)
    m = arm.mass_matrix(q)
    np.testing.assert_array_equal(m, m.T)
    assert np.linalg.eigvalsh(m).min() > 0


@pytest.mark.parametrize("name", ["panda", "ur5", "omni3", "kinova"])
def test_gravity_is_the_gradient_of_potential_energy(name, request, rng):
    arm = request.getfixturevalue(name)
    assert arm.has_gravity
    q, _ = random_state(arm, rng)
    grad = []
    for k in range(arm.nv):
        dv = np.zeros(arm.nv)
        dv[k] = 1.0
        ep = arm.potential_energy(arm.integrate(q, dv, H))
        em = arm.potential_energy(arm.integrate(q, dv, -H))
        grad.append((ep - em) / (2 * H))
    np.testing.assert_allclose(arm.gravity(q), grad, atol=1e-6)


def test_potential_energy_is_minus_m_g_dot_the_centre_of_mass(arm, rng):
    q, v = random_state(arm, rng)
    model = arm.dynamics_model
    data = model.createData()
    com = pin.centerOfMass(model, data, q if arm.twin is None else arm.twin.q(q))
    want = -float(data.mass[0] * model.gravity.linear @ com)
    assert np.isclose(arm.update(q, v).potential_energy, want, rtol=1e-12, atol=1e-12)


def test_panda_fingers_are_locked_by_default(panda):
    assert panda.nv == 7
    assert not any("finger" in n for n in panda.joint_names)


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


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_update_refuses_a_non_finite_state(master, bad):
    q, v = np.zeros(master.nq), np.zeros(master.nv)
    q_bad, v_bad = q.copy(), v.copy()
    q_bad[1], v_bad[0] = bad, bad
    with pytest.raises(NonFiniteStateError, match=r"phantom_omni_2dof: q .* entries \[1\]"):
        master.update(q_bad, v)
    with pytest.raises(NonFiniteStateError, match=r"v .* entries \[0\]"):
        master.update(q, v_bad)
    with pytest.raises(NonFiniteStateError):
        master.check_q(q_bad)
    with pytest.raises(NonFiniteStateError):
        master.check_v(v_bad)
    for getter in GETTERS.values():
        with pytest.raises(NonFiniteStateError):
            getter(master, q_bad, v)


def test_a_non_finite_state_is_a_teleop_error():
    assert issubclass(NonFiniteStateError, TeleopError)


def test_wrong_lengths_are_dimension_errors_naming_the_sizes(kinova):
    with pytest.raises(DimensionError, match="expected nq = 9; joint angles"):
        kinova.check_q(np.zeros(6))
    with pytest.raises(DimensionError, match="v has 2 entries, expected nv = 6"):
        kinova.update(kinova.neutral(), np.zeros(2))


def test_bench_baseline_runs_on_the_public_dynamics_model(arm, rng):
    q, v = random_state(arm, rng)
    model = arm.dynamics_model
    data = model.createData()
    qd = q if arm.twin is None else arm.twin.q(q)
    M = pin.crba(model, data, qd)
    if arm.twin is None:
        np.testing.assert_allclose(M, arm.mass_matrix(q), atol=1e-12)
    else:
        G = arm.twin.G
        np.testing.assert_allclose(G.T @ M @ G, arm.mass_matrix(q), atol=1e-12)
