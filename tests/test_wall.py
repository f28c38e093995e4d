"""Spring-damper walls, eqs. (51)-(52)."""

from __future__ import annotations

import numpy as np

from teleop.environment import Wall


def paper_region():
    return Wall([((0.0, 0.0), (-1.0, 0.0)), ((0.0, -0.2), (0.0, 1.0))], 15.0, 5.0)


def test_no_force_outside_the_region():
    wall = paper_region()
    for x in ([-0.01, -0.3], [0.05, -0.19], [-0.1, 0.0]):
        np.testing.assert_array_equal(wall.force(np.array(x), np.zeros(2)), 0.0)


def test_spring_pushes_out_through_the_nearest_face():
    wall = paper_region()
    f = wall.force(np.array([0.05, -0.21]), np.zeros(2))
    np.testing.assert_allclose(f, [0.0, 15.0 * 0.01])
    f = wall.force(np.array([0.005, -0.25]), np.zeros(2))
    np.testing.assert_allclose(f, [-15.0 * 0.005, 0.0])


def test_damper_adds_to_the_push_when_entering():
    wall = paper_region()
    f = wall.force(np.array([0.05, -0.21]), np.array([0.0, -0.02]))
    np.testing.assert_allclose(f, [0.0, 15 * 0.01 + 5 * 0.02])


def test_wall_never_pulls():
    wall = paper_region()
    f = wall.force(np.array([0.05, -0.201]), np.array([0.0, 0.5]))  # leaving fast
    np.testing.assert_array_equal(f, 0.0)


def test_joint_torque_is_jacobian_transpose(slave):
    wall = paper_region()
    q = np.array([-0.5, -0.8, 0.4])
    x, xdot, J, _ = slave.task_kinematics(q, np.zeros(3))
    np.testing.assert_allclose(wall.joint_torque(x, xdot, J), J.T @ wall.force(x, xdot))
