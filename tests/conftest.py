"""Shared fixtures: the paper's robots and example-robot-data arms, loaded once, and the runs
of ``tests/pinned/runs.py``, simulated once per session."""

from __future__ import annotations

import numpy as np
import pytest
from pinned import runs as pinned_runs_spec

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


class PinnedRuns:
    """The runs of ``tests/pinned/runs.py``, each simulated once per session on first use."""

    def __init__(self) -> None:
        self._runs: dict[str, tuple] = {}

    def get(self, name: str) -> tuple:
        """``(scenario, result, summary)`` of the run ``name``."""
        if name not in self._runs:
            self._runs[name] = pinned_runs_spec.run(pinned_runs_spec.RUNS[name])
        return self._runs[name]


@pytest.fixture(scope="session")
def pinned_runs() -> PinnedRuns:
    """Shared by the pinned-figures test, the paper-run and the pair tests (one run each)."""
    return PinnedRuns()
