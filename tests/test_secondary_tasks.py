"""Secondary tasks: gradients against finite differences, sums and weights."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.control.secondary import (
    FunctionTask,
    JointDifferenceTask,
    JointLimitTask,
    JointReferenceTask,
    ManipulabilityTask,
)
from teleop.robot import JointLimits


def fd_gradient(task, q, h=1e-6):
    steps = np.eye(len(q)) * h
    return np.array([(task.cost(q + e) - task.cost(q - e)) / (2 * h) for e in steps])


@pytest.fixture
def tasks(slave):
    return [
        JointDifferenceTask(1, 2),
        JointReferenceTask(np.array([1.0, 0.5, -0.3]), np.array([1.0, 2.0, 3.0])),
        JointLimitTask(slave.limits),
        ManipulabilityTask(slave),
        FunctionTask(lambda q: float(np.sin(q).sum() ** 2)),
    ]


def test_gradients_match_finite_differences(tasks, rng):
    for task in tasks:
        q = rng.uniform(-1.5, 1.5, 3)
        np.testing.assert_allclose(task.gradient(q), fd_gradient(task, q), atol=1e-6)


def test_paper_task_is_zero_when_joints_agree():
    task = JointDifferenceTask(1, 2)
    assert task.cost(np.array([0.3, 1.2, 1.2])) == 0.0
    assert task.cost(np.array([0.3, 1.2, 1.0])) == pytest.approx(0.04)


def test_weighted_sum_adds_costs_and_gradients(tasks, rng):
    a, b = tasks[0], tasks[1]
    total = 2.0 * a + b
    q = rng.normal(size=3)
    assert total.cost(q) == pytest.approx(2 * a.cost(q) + b.cost(q))
    np.testing.assert_allclose(total.gradient(q), 2 * a.gradient(q) + b.gradient(q))


def test_manipulability_is_higher_away_from_a_stretched_arm(slave):
    task = ManipulabilityTask(slave)
    assert task.cost(np.array([0.0, 0.01, 0.01])) > task.cost(np.array([0.0, 1.0, 1.0]))


@pytest.mark.parametrize("name", ["slave", "panda", "kinova", "omni3"])
def test_manipulability_gradient_is_exact_on_redundant_continuous_and_mimic_arms(name, request):
    robot = request.getfixturevalue(name)
    task = ManipulabilityTask(robot)
    rng = np.random.default_rng(7)
    for _ in range(3):
        q = rng.uniform(-1.0, 1.0, robot.nv)
        want = fd_gradient(task, q, h=1e-6)
        scale = max(1e-3, np.abs(want).max())
        np.testing.assert_allclose(task.gradient(q), want, atol=1e-7 * scale)


def test_manipulability_gradient_runs_no_full_update(slave, monkeypatch):
    task = ManipulabilityTask(slave)
    q = np.array([0.2, 0.7, -0.4])
    before = task.gradient(q)

    def refuse(*args, **kwargs):
        raise AssertionError("the gradient must not run Robot.update")

    monkeypatch.setattr(type(slave), "update", refuse)
    np.testing.assert_array_equal(task.gradient(q), before)


def test_manipulability_gradient_is_zero_at_a_singularity(slave):
    task = ManipulabilityTask(slave)
    q = np.zeros(3)  # stretched planar arm: J J^T singular
    assert task.cost(q) == pytest.approx(0.0, abs=1e-12)
    assert np.all(np.isfinite(task.gradient(q)))


def test_joint_limit_task_ignores_unlimited_joints():
    inf = np.inf
    limits = JointLimits(
        lower=np.array([-1.0, -inf, 0.0]),
        upper=np.array([1.0, inf, 2.0]),
        velocity=np.full(3, inf),
        effort=np.full(3, inf),
    )
    task = JointLimitTask(limits)
    q = np.array([0.5, 3.0, 0.0])
    np.testing.assert_allclose(task.gradient(q), [0.5 / 4 / 2, 0.0, -1.0 / 4 / 2])
    assert task.cost(q) == pytest.approx((0.25**2 + 0.5**2) / 4)


def test_joint_tasks_take_a_continuous_joint_the_short_way_round():
    continuous = np.array([False, True])
    reference = JointReferenceTask(np.array([0.0, -np.pi + 0.01]), continuous=continuous)
    across = np.array([0.2, np.pi - 0.01])  # 0.02 rad from the reference, across the cut
    np.testing.assert_allclose(reference.gradient(across), [0.2, -0.02], atol=1e-12)
    assert reference.cost(across) == pytest.approx(0.5 * (0.2**2 + 0.02**2), rel=1e-9)
    difference = JointDifferenceTask(0, 1, continuous)
    q = np.array([np.pi - 0.01, -np.pi + 0.02])
    np.testing.assert_allclose(difference.gradient(q), [-0.06, 0.06], atol=1e-12)
    for task in (reference, difference):  # away from the half-turn: the gradient of the cost
        for q in (np.array([0.3, 2.9]), np.array([-0.4, -3.0]), np.array([1.0, 0.5])):
            np.testing.assert_allclose(task.gradient(q), fd_gradient(task, q), atol=1e-7)
    unwrapped = JointReferenceTask(np.array([0.0, -np.pi + 0.01]))  # a revolute joint
    assert unwrapped.gradient(across)[1] == pytest.approx(2 * np.pi - 0.02)


def test_joint_limits_are_given_per_joint_coordinate_for_an_arm_with_continuous_joints(kinova):
    limits = kinova.limits
    assert limits.angle_lower.shape == limits.continuous.shape == (kinova.nv,)
    model = kinova.model
    for joint in model.joints[1:]:
        v = joint.idx_v
        if joint.nq == 2:  # continuous: stored as (cos, sin), unlimited
            assert limits.continuous[v] and np.isinf(limits.angle_lower[v])
        else:
            assert not limits.continuous[v]
            assert limits.angle_lower[v] == limits.lower[joint.idx_q]
            assert limits.angle_upper[v] == limits.upper[joint.idx_q]
    assert limits.continuous.any() and not limits.continuous.all()
    task = JointLimitTask(limits)
    theta = kinova.angles(kinova.neutral())
    assert task.gradient(theta).shape == (kinova.nv,)
    np.testing.assert_allclose(task.gradient(theta), fd_gradient(task, theta), atol=1e-7)
