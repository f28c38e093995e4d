"""Seeing a run: PNG figures, the meshcat scene (meshes, camera, trails, force), its HTML export."""

from __future__ import annotations

import matplotlib.image as mpimg
import numpy as np
import pytest
import umsgpack
from viz_helpers import scene_paths, written_run

from teleop.configs import PairConfig
from teleop.simulation import Scenario
from teleop.viz.animation import animate_run, frame_rows, write_html
from teleop.viz.contact_nodes import FORCE_SCALE_M_PER_N
from teleop.viz.meshes import cluster_mesh
from teleop.viz.plots import FIGURES
from teleop.viz.replay import load_run, scene_for, show_row
from teleop.viz.scene import GHOST_TRAIL, static_viewer


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """A 13 s paper run (it reaches the wall) written as `teleop run` writes it."""
    return written_run(tmp_path_factory, "paper", "paper", "--duration", "13")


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
    scenario, log = load_run(short_run)
    scene = scene_for(scenario, viewer=static_viewer())
    for k in range(0, log.rows, 400):
        show_row(scene, log, k)
    paths = scene_paths(scene.viewer.window)
    for node in ("master", "slave"):
        shapes = [p for p in paths if p.startswith(f"/meshcat/{node}/")]
        assert len(shapes) == len(scene.arms[node].shapes) > 0, node
    assert any(p.startswith("/meshcat/walls/") for p in paths)
    assert "/meshcat/trails/master" in paths and "/meshcat/trails/slave" in paths


def test_arms_stand_side_by_side():
    scenario = Scenario.from_config(PairConfig.load("paper").with_overrides(duration_s=0.1))
    scene = scene_for(scenario, viewer=static_viewer())
    assert np.linalg.norm(scene.bases["master"][:3, 3] - scene.bases["slave"][:3, 3]) > 0.3


def test_arms_have_two_distinct_colours():
    scenario = Scenario.from_config(PairConfig.load("paper").with_overrides(duration_s=0.1))
    paths = scene_paths(scene_for(scenario, viewer=static_viewer()).viewer.window)
    colours = {
        node: {c["object"]["materials"][0]["color"] for p, c in paths.items() if f"/{node}/" in p}
        for node in ("master", "slave")
    }
    assert len(colours["master"]) == len(colours["slave"]) == 1
    assert colours["master"] != colours["slave"]


def test_mesh_thinning_keeps_the_outline_and_drops_collapsed_triangles(rng):
    # a finely tessellated unit sphere: 2 * 60 * 120 triangles
    th, ph = np.meshgrid(np.linspace(0, np.pi, 61), np.linspace(0, 2 * np.pi, 121), indexing="ij")
    v = np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], -1).reshape(-1, 3)
    idx = np.arange(61 * 121).reshape(61, 121)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    faces = np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)]).reshape(-1, 3)
    cell = 0.1
    thin_v, thin_f = cluster_mesh(v, faces, cell)
    assert len(thin_f) < 0.3 * len(faces)
    assert np.all(thin_f[:, 0] != thin_f[:, 1]) and np.all(thin_f[:, 1] != thin_f[:, 2])
    assert len(np.unique(np.sort(thin_f, axis=1), axis=0)) == len(thin_f)
    radius = np.linalg.norm(thin_v, axis=1)  # merged vertices stay within a cell of the surface
    assert radius.max() <= 1.0 + 1e-12 and radius.min() > 1.0 - np.sqrt(3) * cell
    assert np.allclose(thin_v.min(axis=0), -1, atol=cell)
    assert np.allclose(thin_v.max(axis=0), 1, atol=cell)
    same_v, same_f = cluster_mesh(v, faces, 0.0)
    assert same_f.shape == faces.shape


def test_wall_force_bar_is_the_force_times_its_scale(short_run):
    scenario, log = load_run(short_run)
    scene = scene_for(scenario, viewer=static_viewer())
    x2, f = np.array([0.3, 0.1]), np.array([-2.0, 0.5])
    T, length = scene.force.pose(x2, f)
    assert np.isclose(length, FORCE_SCALE_M_PER_N * np.linalg.norm(f))
    f_world = scene.bases["slave"][:3, :3] @ np.array([f[0], f[1], 0.0])
    assert np.allclose(T[:3, 2], f_world / np.linalg.norm(f_world))
    assert np.allclose(T[:3, 3], scene.embed("slave", x2))
    assert scene.force.pose(x2, np.zeros(2))[1] < 1e-5  # no contact: a dot


def test_live_view_draws_the_wall_force_while_in_contact(short_run):
    scenario, log = load_run(short_run)
    scene = scene_for(scenario, viewer=static_viewer())
    f_e = log.block("f_e")
    contact = int(np.argmax(np.linalg.norm(f_e, axis=1)))
    for k, touching in ((0, False), (contact, True)):
        show_row(scene, log, k)
        commands = [umsgpack.unpackb(c) for c in scene.viewer.window.commands()]
        bar = next(c for c in commands if c["path"] == "/meshcat/wall_force")
        T = np.array(bar["matrix"]).reshape(4, 4).T  # meshcat sends column-major
        length = np.linalg.norm(T[:3, 2])
        expected = FORCE_SCALE_M_PER_N * np.linalg.norm(f_e[k]) if touching else 1e-6
        assert np.isclose(length, expected, rtol=1e-6), (k, length, expected)
        assert np.allclose(T[:3, 3], scene.embed("slave", log.block("x2")[k]))


def test_ghost_trail_is_translucent_and_trails_clear(short_run):
    scenario, log = load_run(short_run)
    scene = scene_for(scenario, viewer=static_viewer())
    for k in range(0, 400, 100):
        show_row(scene, log, k)
        scene.show_ghost(log.block("x1")[max(0, k - 100)])
    ghost = scene.trails[GHOST_TRAIL]
    assert len(ghost.points) == 4 and ghost.opacity < 1
    material = scene_paths(scene.viewer.window)["/meshcat/trails/ghost"]["object"]["materials"][0]
    assert material["transparent"] and material["opacity"] == ghost.opacity
    scene.clear_trails()
    assert all(len(t.points) == 0 for t in scene.trails.values())
    assert not any(p.startswith("/meshcat/trails/") for p in scene_paths(scene.viewer.window))


def test_static_window_keeps_the_latest_state_of_each_node():
    viewer = static_viewer()
    viewer["a"]["b"].set_property("visible", False)
    viewer["a"]["b"].set_property("visible", True)
    viewer["a"]["c"].set_transform(np.eye(4))
    viewer["a"].delete()
    viewer["d"].set_transform(np.eye(4))
    decoded = [umsgpack.unpackb(c) for c in viewer.window.commands()]
    assert [c["path"] for c in decoded] == ["/meshcat/d"]
    viewer["e"].set_property("visible", False)
    viewer["e"].set_property("visible", True)
    values = [umsgpack.unpackb(c)["value"] for c in viewer.window.commands()[1:]]
    assert values == [True]


def test_animation_has_one_keyframe_per_frame_for_every_shape(short_run):
    scenario, log = load_run(short_run)
    scene = scene_for(scenario, viewer=static_viewer())
    frames = animate_run(scene, log, fps=10.0)
    t = log.column("t")
    assert frames == len(frame_rows(t, 10.0)) and abs(frames - 10.0 * (t[-1] - t[0])) <= 2
    animation = [umsgpack.unpackb(c) for c in scene.viewer.window.commands()][-1]
    assert animation["type"] == "set_animation"
    tracks = {a["path"]: a["clip"]["tracks"] for a in animation["animations"]}
    shapes = [f"/meshcat/{n}/{s}" for n, arm in scene.arms.items() for s in arm.shapes]
    assert set(shapes) | {"/meshcat/wall_force"} == set(tracks)
    for path in shapes:
        assert all(len(track["keys"]) == frames for track in tracks[path])
    scale = next(tr for tr in tracks["/meshcat/wall_force"] if tr["name"] == ".scale")
    lengths = np.array([k["value"][2] for k in scale["keys"]])
    expected = FORCE_SCALE_M_PER_N * np.linalg.norm(log.block("f_e")[frame_rows(t, 10.0)], axis=1)
    assert np.allclose(np.maximum(lengths, 1e-6), np.maximum(expected, 1e-6))
    assert lengths.max() > 0.02  # the run presses on the wall


def test_replay_html_writes_one_self_contained_page(short_run, tmp_path):
    from teleop.cli.main import main

    page = tmp_path / "run.html"
    assert main(["replay", str(short_run), "--html", str(page)]) == 0
    text = page.read_text()
    assert "MeshCat.Viewer" in text and "teleopCommandsLoaded" in text
    assert "<script src" not in text and "<link" not in text  # nothing fetched
    assert page.stat().st_size < 5e6


def test_replay_html_into_a_missing_folder_is_refused(short_run, tmp_path, capsys):
    from teleop.cli.main import main

    target = tmp_path / "missing" / "run.html"
    assert main(["replay", str(short_run), "--html", str(target)]) == 2
    err = capsys.readouterr().err
    assert "--html" in err and "folder does not exist" in err and len(err.splitlines()) == 1
    assert not target.exists()


def test_replay_html_into_a_folder_is_refused_and_writes_nothing(short_run, tmp_path, capsys):
    from cli_helpers import assert_refused

    err = assert_refused(["replay", short_run, "--html", tmp_path], capsys, tmp_path, "--html")
    assert "is a folder" in err and "give a file name" in err


def test_write_html_into_a_folder_is_a_config_error(short_run, tmp_path):
    from teleop.errors import ConfigError

    scenario, log = load_run(short_run)
    with pytest.raises(ConfigError, match="is a folder"):
        write_html(scenario, log, tmp_path, fps=5.0)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("speed", ["nan", "inf", "0", "-2"])
def test_replay_refuses_a_speed_that_is_not_a_finite_positive_number(
    short_run, tmp_path, capsys, speed
):
    from cli_helpers import assert_refused

    err = assert_refused(["replay", short_run, "--speed", speed], capsys, tmp_path, "--speed")
    assert "give a finite speed factor > 0" in err


def test_write_html_returns_the_page(short_run, tmp_path):
    scenario, log = load_run(short_run)
    path = write_html(scenario, log, tmp_path / "a.html", fps=5.0)
    assert path.read_text().startswith("<!DOCTYPE html>")


# ---------------------------------------------------------------- objects (MuJoCo plant)
def test_run_without_objects_logs_no_pose(short_run):
    scenario, log = load_run(short_run)
    assert not [g.name for g in log.layout.groups if g.name.startswith("pose_")]
    scene = scene_for(scenario, viewer=static_viewer())
    assert not [p for p in scene_paths(scene.viewer.window) if "/objects/" in p]


@pytest.fixture(scope="module")
def delayed_run(tmp_path_factory):
    """A 1 s run of paper_delayed (over the simulated link), written as `teleop run` writes it."""
    return written_run(tmp_path_factory, "run", "paper_delayed", "--duration", "1", "--no-plots")


def test_a_linked_run_shows_the_delayed_master_as_a_ghost_on_the_slave(delayed_run):
    scenario, log = load_run(delayed_run)
    scene = scene_for(scenario, viewer=static_viewer())
    k = log.rows - 1
    show_row(scene, log, k)
    x2, xE = log.block("x2")[k], log.block("xE_delayed")[k]
    ghost = scene.trails[GHOST_TRAIL].points
    assert len(ghost) == 1
    np.testing.assert_allclose(ghost[-1], scene.embed("slave", x2[:2] + xE[:2]), atol=1e-12)
    animate_run(scene, log)  # the exported animation draws the whole delayed trail
    assert len(scene.trails[GHOST_TRAIL].points) == min(
        log.rows, scene.trails[GHOST_TRAIL].max_points
    )


def test_a_run_without_a_link_shows_no_ghost(short_run):
    scenario, log = load_run(short_run)
    scene = scene_for(scenario, viewer=static_viewer())
    show_row(scene, log, 10)
    assert len(scene.trails[GHOST_TRAIL].points) == 0
