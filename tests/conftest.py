"""Shared fixtures: the paper's robots and two example-robot-data arms, loaded once."""

from __future__ import annotations

import numpy as np
import pytest

from teleop import Robot


@pytest.fixture(scope="session")
def master() -> Robot:
    return Robot.from_urdf("phantom_omni_2dof", frame="ee", task="xy", gravity=False)


@pytest.fixture(scope="session")
def slave() -> Robot:
    return Robot.from_urdf("planar_3r", frame="ee", task="xy", gravity=False)


@pytest.fixture(scope="session")
def panda() -> Robot:
    return Robot.from_example_robot_data("panda", frame="panda_hand_tcp", task="xyz")


@pytest.fixture(scope="session")
def ur5() -> Robot:
    return Robot.from_example_robot_data("ur5", frame="tool0", task="xyz")


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(1234)


@pytest.fixture(scope="session")
def omni3() -> Robot:
    return Robot.from_urdf("phantom_omni_3dof", frame="ee", task="xyz")


@pytest.fixture(scope="session")
def kinova() -> Robot:
    return Robot.from_example_robot_data("kinova", frame="j2s6s200_end_effector", task="xyz")


@pytest.fixture(scope="session")
def panda_pose() -> Robot:
    return Robot.from_example_robot_data("panda", frame="panda_hand_tcp", task="pose")
