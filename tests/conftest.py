"""Shared fixtures: the paper's robots and example-robot-data arms, loaded once, and the runs
of ``tests/pinned/runs.py``, simulated once per session."""

from __future__ import annotations

import importlib
import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest
from pinned import runs as pinned_runs_spec

import teleop
from teleop import Robot


def _import_urdf_package_from_source_tree() -> None:
    """Make ``teleop.urdf`` importable when teleop is imported from a source tree.

    pyproject's ``package-dir`` installs the top-level ``urdf/`` folder as ``teleop.urdf``;
    ``python -m pytest`` in a checkout imports ``teleop`` from the checkout instead, where
    that package does not exist. The URDF files themselves are found either way
    (``teleop.robot.urdf_loading.packaged_urdf_dir``); this gives the tests the generator
    module (``teleop.urdf.generate``) in the same way, from the ``urdf/`` beside ``teleop/``.
    """
    try:
        importlib.import_module("teleop.urdf")
        return
    except ModuleNotFoundError:
        pass
    folder = Path(teleop.__file__).resolve().parents[1] / "urdf"
    spec = importlib.util.spec_from_file_location(
        "teleop.urdf", folder / "__init__.py", submodule_search_locations=[str(folder)]
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules["teleop.urdf"] = module
    spec.loader.exec_module(module)
    teleop.urdf = module


_import_urdf_package_from_source_tree()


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


@pytest.fixture
def in_process_dask(monkeypatch):
    """Sweeps on one worker thread of this process (fast, and a monkeypatch reaches the points)."""
    import logging
    from contextlib import contextmanager

    from distributed import Client

    @contextmanager
    def client(workers, scheduler, timeout_s=10.0):
        options = {"n_workers": 1, "threads_per_worker": 1, "dashboard_address": None}
        with Client(processes=False, silence_logs=logging.ERROR, **options) as local:
            yield local

    monkeypatch.setattr("teleop.sweep.runner.dask_client", client)


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A finished 0.2 s ``teleop run paper`` folder (no plots), made once per test module.

    Tests that change it work on a copy.
    """
    from teleop.cli.main import main

    out = tmp_path_factory.mktemp("finished") / "run"
    assert main(["run", "paper", "--duration", "0.2", "--no-plots", "--out", str(out)]) == 0
    return out
