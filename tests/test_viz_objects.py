"""Objects in the viewer: each drawn with its shape, size, colour and pose; a run's loose
objects logged and moved on replay; walls drawn with the MuJoCo plant."""

from __future__ import annotations

import numpy as np
import pytest
import umsgpack
from viz_helpers import scene_paths, written_run

from teleop.configs import PairConfig
from teleop.simulation import Scenario
from teleop.viz.animation import animate_run, frame_rows
from teleop.viz.replay import load_run, scene_for, show_row
from teleop.viz.scene import TeleopScene, static_viewer


@pytest.fixture(scope="module")
def box_run(tmp_path_factory):
    """1 s of the shipped panda_box (MuJoCo, semi-implicit) written as `teleop run` writes it."""
    args = ["panda_box", "--duration", "1", "--integrator", "semi_implicit"]
    return written_run(tmp_path_factory, "box", *args)


def _matrix(command: dict) -> np.ndarray:
    """A set_transform command's 4x4 matrix (meshcat sends it column-major)."""
    return np.array(command["matrix"], dtype=float).reshape(4, 4).T


def test_scene_draws_each_object_with_its_shape_size_colour_and_pose():
    from teleop.plants.objects import SceneObject

    objects = [
        SceneObject("box", (0.1, 0.2, 0.3), (0.5, 0.0, 0.1), (0.0, 0.0, 0.3), name="b"),
        SceneObject("sphere", (0.05,), (0.4, 0.1, 0.2), name="s", mass_kg=0.2),
        SceneObject("cylinder", (0.03, 0.12), (0.3, -0.1, 0.2), name="c", rgba=(1, 0, 0, 0.5)),
        SceneObject("plane", (), (0.0, 0.0, -0.2), name="p"),
    ]
    scenario = Scenario.from_config(PairConfig.load("paper").with_overrides(duration_s=0.1))
    viewer = static_viewer()
    base = np.eye(4)
    base[:3, 3] = [0.2, 0.7, 0.0]
    scene = TeleopScene(scenario.master, scenario.slave, None, base, viewer=viewer, objects=objects)
    assert scene.objects.loose == ("s",)
    paths = scene_paths(viewer.window)
    drawn = sorted(p for p in paths if p.startswith("/meshcat/objects/"))
    assert drawn == [f"/meshcat/objects/{n}/shape" for n in "bcps"]
    geometry = {n: paths[f"/meshcat/objects/{n}/shape"]["object"]["geometries"][0] for n in "bscp"}
    assert [geometry["b"][k] for k in ("width", "height", "depth")] == [0.1, 0.2, 0.3]
    assert geometry["s"]["type"] == "SphereGeometry" and geometry["s"]["radius"] == 0.05
    c = geometry["c"]
    assert c["type"] == "CylinderGeometry" and (c["height"], c["radiusTop"]) == (0.12, 0.03)
    assert geometry["p"]["type"] == "BoxGeometry" and geometry["p"]["depth"] < 0.01
    red = paths["/meshcat/objects/c/shape"]["object"]["materials"][0]
    assert red["color"] == 0xFF0000 and red["opacity"] == 0.5 and red["transparent"]
    decoded = [umsgpack.unpackb(x) for x in viewer.window.commands()]
    moves = {d["path"]: _matrix(d) for d in decoded if d["type"] == "set_transform"}
    assert np.allclose(moves["/meshcat/objects"], base)  # the slave's base frame, as the arms
    box = moves["/meshcat/objects/b"]
    assert np.allclose(box[:3, 3], [0.5, 0.0, 0.1])
    assert np.allclose(box[:2, 0], [np.cos(0.3), np.sin(0.3)])  # yaw 0.3 rad
    # meshcat's cylinder lies along y: its offset turns y onto the object's z
    assert np.allclose(moves["/meshcat/objects/c/shape"][:3, :3] @ [0, 1, 0], [0, 0, 1])
    assert np.isclose(moves["/meshcat/objects/p/shape"][2, 3], -geometry["p"]["depth"] / 2)


def test_box_run_logs_the_loose_box_pose_and_only_it(box_run):
    scenario, log = load_run(box_run)
    poses = [g.name for g in log.layout.groups if g.name.startswith("pose_")]
    assert poses == ["pose_box"]  # the table is fixed: no pose
    pose = log.block("pose_box")
    assert np.allclose(pose[0], [0.39, 0.0, 0.45, 1.0, 0.0, 0.0, 0.0])  # as configured
    assert np.allclose(np.linalg.norm(pose[:, 3:], axis=1), 1.0)
    # resting on the table top (z = 0.42 m): its centre stays 3 cm above it
    assert np.all(np.abs(pose[:, 2] - 0.45) < 1e-3)


def test_replay_moves_the_box_where_the_run_logged_it(box_run):
    scenario, log = load_run(box_run)
    scene = scene_for(scenario, viewer=static_viewer())
    paths = scene_paths(scene.viewer.window)
    assert {"/meshcat/objects/box/shape", "/meshcat/objects/table/shape"} <= set(paths)
    pose = log.block("pose_box")
    last = pose[-1].copy()
    show_row(scene, log, log.rows - 1)
    decoded = [umsgpack.unpackb(x) for x in scene.viewer.window.commands()]
    moved = next(d for d in decoded if d["path"] == "/meshcat/objects/box")
    assert np.allclose(_matrix(moved)[:3, 3], last[:3])
    frames = animate_run(scene, log, fps=10.0)
    animation = [umsgpack.unpackb(c) for c in scene.viewer.window.commands()][-1]
    tracks = {a["path"]: a["clip"]["tracks"] for a in animation["animations"]}
    box = {tr["name"]: tr["keys"] for tr in tracks["/meshcat/objects/box"]}
    assert len(box[".position"]) == frames > 5
    rows = frame_rows(log.column("t"), 10.0)
    assert np.allclose([k["value"] for k in box[".position"]], pose[rows, :3])
    assert "/meshcat/objects/table" not in tracks  # fixed: drawn once


def test_walls_are_drawn_with_the_mujoco_plant_too():
    config = PairConfig.load("paper").with_overrides(duration_s=0.1, plant="mujoco")
    scene = scene_for(Scenario.from_config(config), viewer=static_viewer())
    assert any(p.startswith("/meshcat/walls/") for p in scene_paths(scene.viewer.window))
