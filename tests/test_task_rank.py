"""Structural rank of the task Jacobian: an arm that can never move along a task axis."""

from __future__ import annotations

import numpy as np
import pytest

from teleop import Robot
from teleop.errors import DimensionError
from teleop.robot.task_rank import check_task_rank, task_rank


def _fd_rank(robot: Robot, q: np.ndarray, h: float = 1e-6) -> int:
    """Rank of a central-difference Jacobian of the task position (position tasks)."""
    cols = []
    for k in range(robot.nv):
        e = np.zeros(robot.nv)
        e[k] = h
        plus = robot.task_position(robot.integrate(q, e, 1.0))
        minus = robot.task_position(robot.integrate(q, -e, 1.0))
        cols.append((plus - minus) / (2 * h))
    return int(np.linalg.matrix_rank(np.array(cols).T, tol=1e-6))


def test_a_planar_arm_cannot_move_along_z_at_any_configuration():
    robot = Robot.from_urdf("planar_3r", task="xyz")
    rank = task_rank(robot)
    assert rank.deficient and (rank.rank, rank.dim, rank.dead) == (2, 3, ("z",))
    assert rank.subtasks[0] == "xy" and "xz" not in rank.subtasks
    rng = np.random.default_rng(7)
    for _ in range(3):  # the finite-difference Jacobian agrees: rank 2 everywhere
        q = robot.configuration(rng.uniform(-np.pi, np.pi, robot.nv))
        assert _fd_rank(robot, q) == 2


@pytest.mark.parametrize("urdf, task", [("planar_3r", "xy"), ("panda", "pose")])
def test_an_arm_with_full_rank_somewhere_is_not_deficient(urdf, task):
    robot = Robot.from_example_robot_data(urdf, task=task) if urdf == "panda" else None
    robot = robot or Robot.from_urdf(urdf, task=task)
    rank = task_rank(robot)
    assert not rank.deficient and rank.rank == robot.task_dim and rank.dead == ()
    check_task_rank(robot, "slave")  # no error


def test_a_singular_start_pose_is_not_a_structural_deficiency():
    robot = Robot.from_urdf("planar_3r", task="xy")
    stretched = np.zeros(robot.nq)
    assert np.linalg.matrix_rank(robot.task_jacobian(stretched), tol=1e-9) == 1
    assert not task_rank(robot).deficient


def test_the_draws_leave_the_global_random_state_alone():
    robot = Robot.from_urdf("planar_3r", task="xyz")
    np.random.seed(3)
    expected = np.random.random()
    np.random.seed(3)
    task_rank(robot)
    assert np.random.random() == expected


def test_a_deficient_slave_is_refused_naming_rank_axis_and_the_smaller_task():
    robot = Robot.from_urdf("planar_3r", task="xyz")
    with pytest.raises(DimensionError, match=r"slave 'planar_3r'.*rank 2.*along z.*--task xy"):
        check_task_rank(robot, "slave")


def test_a_deficient_master_with_no_square_subtask_is_told_to_change_arm():
    robot = Robot.from_urdf("planar_3r", task="xyz")
    with pytest.raises(DimensionError, match=r"master 'planar_3r'.*along z.*another master arm"):
        check_task_rank(robot, "master")
