"""Seeing a run: PNG figures, the meshcat scene, and a replay in headless Chromium."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time

import matplotlib.image as mpimg
import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.simulation import Scenario
from teleop.viz.plots import FIGURES
from teleop.viz.replay import scene_for, show_row
from teleop.viz.scene import close_viewer

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """A 13 s paper run (it reaches the wall) written as `teleop run` writes it."""
    out = tmp_path_factory.mktemp("run") / "paper"
    proc = subprocess.run(
        [sys.executable, "-m", "teleop", "run", "paper", "--duration", "13", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=out.parent,
    )
    assert proc.returncode == 0, proc.stderr
    return out


def test_run_writes_one_real_figure_per_plot(short_run):
    pngs = sorted((short_run / "plots").glob("*.png"))
    assert len(pngs) == len(FIGURES)
    for png in pngs:
        image = mpimg.imread(png)
        assert image.shape[0] > 300 and image.shape[1] > 500
        gray = image[..., :3].mean(axis=2)
        assert gray.std() > 0.05  # not a blank image
        assert len(np.unique((gray * 255).astype(int))) > 20  # lines, text, legend


def test_plot_command_rewrites_the_figures(short_run, tmp_path):
    from teleop.cli.main import main

    assert main(["plot", str(short_run), "--out", str(tmp_path)]) == 0
    assert len(list(tmp_path.glob("*.png"))) == len(FIGURES)


def test_scene_holds_both_robots_walls_and_trails(short_run):
    from teleop.viz.replay import load_run

    scenario, log = load_run(short_run)
    with scene_for(scenario) as scene:
        for k in range(0, log.rows, 400):
            show_row(scene, log, k)
        paths = scene.served_paths()
        for node in scene.node_paths():
            assert any(p.startswith(node + "/") for p in paths), node
        assert any(p.startswith("/meshcat/walls/") for p in paths)
        assert any(p.startswith("/meshcat/trails/master") for p in paths)
        assert any(p.startswith("/meshcat/trails/slave") for p in paths)


def test_arms_stand_side_by_side():
    scenario = Scenario.from_config(PairConfig.load("paper").with_overrides(duration_s=0.1))
    with scene_for(scenario) as scene:
        assert np.linalg.norm(scene.bases["master"][:3, 3] - scene.bases["slave"][:3, 3]) > 0.3


def screenshot(url: str, path, profile) -> np.ndarray:
    subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--disable-quic",
            f"--user-data-dir={profile}",
            "--window-size=800,600",
            "--virtual-time-budget=8000",
            f"--screenshot={path}",
            url,
        ],
        capture_output=True,
        timeout=120,
        check=True,
    )
    return mpimg.imread(path)[..., :3]


@pytest.mark.skipif(
    CHROMIUM is None and not os.environ.get("TELEOP_REQUIRE_BROWSER"),
    reason="Chromium is not installed (apt-get install chromium); .ci/run installs it",
)
def test_browser_shows_the_arms_of_a_replay(short_run, tmp_path):
    import meshcat

    assert CHROMIUM is not None, "TELEOP_REQUIRE_BROWSER is set but Chromium is missing"

    replay = subprocess.Popen(
        [sys.executable, "-m", "teleop", "replay", str(short_run), "--speed", "20", "--hold"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    blank = meshcat.Visualizer()
    try:
        url, held = None, False
        deadline = time.time() + 120
        while not held and time.time() < deadline:
            line = replay.stdout.readline()
            if line.startswith("viewer: "):
                url = line.split(" ", 1)[1].strip()
            held = line.startswith("holding the viewer open")
        assert url and held, "teleop replay printed no viewer URL or did not finish playing"
        shown = screenshot(url, tmp_path / "replay.png", tmp_path / "profile1")
        empty = screenshot(blank.url(), tmp_path / "blank.png", tmp_path / "profile2")
    finally:
        os.killpg(replay.pid, signal.SIGTERM)
        replay.wait(timeout=30)
        close_viewer(blank)
    assert shown.shape == empty.shape
    changed = np.abs(shown - empty).max(axis=2) > 0.1
    assert changed.mean() > 0.002, "the replay looks like an empty scene"
    warm = shown[..., 0] - shown[..., 2] > 0.2  # the slave's orange links; the sky is blue
    warm_empty = empty[..., 0] - empty[..., 2] > 0.2  # the red axis of the origin triad
    assert warm.sum() > warm_empty.sum() + 20, "the slave's orange links are not in the picture"
