"""The run's figures: drawn from a log with its layout, without touching pyplot's state."""

from __future__ import annotations

import os
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.simulation import RunLog, Scenario
from teleop.viz.plots import FIGURES, LINK_FIGURES, write_figures


@pytest.fixture(scope="module")
def saved_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("run")
    scenario = Scenario.from_config(PairConfig.load("paper").with_overrides(duration_s=0.3))
    scenario.run().log.write(folder)
    return folder


@pytest.fixture(scope="module")
def linked_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("linked")
    config = PairConfig.load("paper_delayed").with_overrides(
        {"link.passivity": "tank", "integrator": "semi_implicit"}, duration_s=1.0
    )
    Scenario.from_config(config).run().log.write(folder)
    return folder


def test_every_figure_is_written_from_a_read_back_log(saved_run, tmp_path):
    paths = write_figures(RunLog.read(saved_run), tmp_path)
    assert len(paths) == len(FIGURES)
    for path in paths:
        image = mpimg.imread(path)
        assert image.shape[0] > 100 and np.ptp(image) > 0  # drawn, not blank


def test_a_run_without_a_link_draws_no_link_figure(saved_run, tmp_path):
    names = {p.name for p in write_figures(RunLog.read(saved_run), tmp_path)}
    assert "link_energy.png" not in names and "hand_and_wall_forces.png" not in names
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)


def test_a_linked_run_also_draws_link_energy_and_hand_against_wall_force(linked_run, tmp_path):
    paths = write_figures(RunLog.read(linked_run), tmp_path)
    assert len(paths) == len(FIGURES) + len(LINK_FIGURES)
    names = [p.name for p in paths]
    assert names[-2:] == ["link_energy.png", "hand_and_wall_forces.png"]
    for path in paths[-2:]:
        image = mpimg.imread(path)
        assert image.shape[0] > 100 and np.ptp(image) > 0  # drawn, not blank


def test_importing_the_plots_selects_no_backend_and_no_pyplot():
    code = (
        "import sys, matplotlib, teleop.viz.plots\n"
        "print('matplotlib.pyplot' in sys.modules, "
        "matplotlib.rcParams._get_backend_or_none())"
    )
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}  # no backend asked for
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    )
    assert out.stdout.split() == ["False", "None"]


def test_the_energy_figure_calls_c2_a_bound_not_the_measured_maximum(
    saved_run, tmp_path, monkeypatch
):
    from matplotlib.figure import Figure

    from teleop.viz.plots import energy

    titles = []
    save = Figure.savefig

    def recording_save(fig, *args, **kwargs):
        titles.append(fig.axes[0].get_title())
        return save(fig, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", recording_save)
    energy(RunLog.read(saved_run), tmp_path)
    assert "W_ctrl <= c^2" in titles[0] and "not its max" in titles[0]
    assert "max W_ctrl is c^2" not in titles[0]  # (the max is measured; c^2 bounds it, eq. 15)
