"""A whole run as a meshcat animation: one HTML file (play, pause, scrub) or a Jupyter cell.

The arms' shapes, the wall-force bar and the loose objects get one keyframe per frame
(position, rotation; the bar's length as a scale track); the trails of the whole run are
drawn once, in full. The page is written by a :func:`~teleop.viz.scene.static_viewer`: no
server, openable from disk, and a notebook saved with the cell's output still plays the run.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from meshcat.animation import Animation

from teleop.errors import ConfigError
from teleop.simulation.run_log import RunLog
from teleop.simulation.scenario import Scenario
from teleop.user_files import write_text
from teleop.viz.object_nodes import logged_poses
from teleop.viz.replay import delayed_master, frame_run, scene_for
from teleop.viz.scene import GHOST_TRAIL, MASTER_NODE, SLAVE_NODE, TeleopScene, static_viewer

ANIMATION_FPS = 30.0  # frames per second of run time in an exported animation


def frame_rows(t: np.ndarray, fps: float = ANIMATION_FPS) -> np.ndarray:
    """Log rows to show at ``fps`` frames per second of run time ``t`` [s] (first and last kept)."""
    times = np.arange(t[0], t[-1] + 1e-9, 1.0 / fps)
    rows = np.minimum(np.searchsorted(t, times), len(t) - 1)
    return np.unique(np.append(rows, len(t) - 1))


def animate_run(scene: TeleopScene, log: RunLog, fps: float = ANIMATION_FPS) -> int:
    """Draw the run's full trails and set its animation on the scene; return the frame count.

    The camera frames the whole run (:func:`frame_run`).
    """
    view = log.view()
    q1, q2, x1, x2, f_e = (view.block(name) for name in ("q1", "q2", "x1", "x2", "f_e"))
    rows = frame_rows(view.column("t"), fps)
    poses = {name: view.block(grp) for name, grp in logged_poses(log.layout).items()}
    scene.trails[MASTER_NODE].set_points(np.array([scene.embed(MASTER_NODE, x) for x in x1]))
    scene.trails[SLAVE_NODE].set_points(np.array([scene.embed(SLAVE_NODE, x) for x in x2]))
    ghost = delayed_master(log.layout, view.data)
    if ghost is not None:  # a run over a link: the master as the slave site saw it
        scene.trails[GHOST_TRAIL].set_points(np.array([scene.embed(SLAVE_NODE, x) for x in ghost]))
    animation = Animation(default_framerate=fps)
    for frame, k in enumerate(rows):
        with animation.at_frame(scene.viewer, frame) as at:
            scene.arms[MASTER_NODE].draw(at, q1[k])
            scene.arms[SLAVE_NODE].draw(at, q2[k])
            scene.draw_force(at, x2[k], f_e[k])
            if poses:  # the loose objects, where the run moved them
                scene.objects.place(at, {name: pose[k] for name, pose in poses.items()})
    frame_run(scene, log)
    scene.show(q1[0], q2[0], trail=False)
    scene.draw_force(scene.viewer, x2[0], f_e[0])
    if poses:
        scene.objects.place(scene.viewer, {name: pose[0] for name, pose in poses.items()})
    scene.viewer.set_animation(animation, play=True, repetitions=1)
    return len(rows)


def animated_scene(scenario: Scenario, log: RunLog, fps: float = ANIMATION_FPS) -> TeleopScene:
    """The scenario's scene on a static viewer, holding the run as an animation."""
    scene = scene_for(scenario, viewer=static_viewer("teleop run"))
    animate_run(scene, log, fps)
    return scene


def write_html(scenario: Scenario, log: RunLog, path: str | Path, fps: float = ANIMATION_FPS):
    """Write the run as one self-contained HTML page at ``path``; return the path.

    The page is written beside ``path`` and renamed onto it once whole: a full disk leaves
    no part of a page, and an earlier file at ``path`` as it was.

    Raises:
        ConfigError: ``path`` is a folder (nothing is written).
        WriteError: the page could not be written (nothing is left of it).
    """
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"HTML file {str(path)!r} is a folder; give a file name (e.g. run.html)")
    html = animated_scene(scenario, log, fps).static_html()
    write_text(path, html, f"the HTML file {str(path)!r}")
    return path


def animation_cell(scenario: Scenario, log: RunLog, height: int = 480, fps: float = 15.0):
    """The run as an inline, self-contained Jupyter cell (play, pause, scrub)."""
    return animated_scene(scenario, log, fps).jupyter_cell(height)
