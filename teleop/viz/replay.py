"""Scenes from scenarios, live views of a running simulation, and replays of saved runs."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from teleop.errors import ConfigError
from teleop.simulation import run_folder
from teleop.simulation.run_log import RunLog
from teleop.simulation.scenario import Scenario
from teleop.viz.arm_nodes import reach
from teleop.viz.object_nodes import logged_poses
from teleop.viz.scene import MASTER_NODE, SLAVE_NODE, TeleopScene, base_transform


def scene_for(scenario: Scenario, viewer=None) -> TeleopScene:
    """The scene of a scenario: bases from the config, side by side when both are at 0.

    Side by side: the bases move apart along y until their reaches (r1, r2 [m]) are 0.1 m
    apart, so the arms cannot meet. The arms are shown at the run's start, the camera framed
    on them there.
    """
    c = scenario.config
    bases = [base_transform(c[arm]["base_xyz"], c[arm]["base_rpy"]) for arm in ("master", "slave")]
    if np.allclose(bases[0], bases[1]):
        gap = 0.5 * (reach(scenario.master) + reach(scenario.slave)) + 0.05
        bases[0][1, 3] -= gap
        bases[1][1, 3] += gap
    env = scenario.simulator.environment
    walls = [] if env is None else env.parts
    options = getattr(scenario.simulator.slave_plant, "options", None)  # a MuJoCo plant's
    walls = walls or list(getattr(options, "walls", ()))  # walls built as MuJoCo boxes
    objects = scene_objects(scenario)
    scene = TeleopScene(
        scenario.master, scenario.slave, bases[0], bases[1], walls, viewer, objects=objects
    )
    q0 = {MASTER_NODE: scenario.q1_0, SLAVE_NODE: scenario.q2_0}
    scene.show(q0[MASTER_NODE], q0[SLAVE_NODE], trail=False)
    hands = [scene.embed(n, r.task_position(q0[n])) for n, r in scene.robots.items()]
    scene.frame_camera(scene.arm_points(*q0.values()), np.array(hands))
    return scene


def scene_objects(scenario: Scenario) -> list:
    """The config's ``[[objects]]`` as ``SceneObject``s (imports MuJoCo only if there are any)."""
    entries = scenario.config.model.objects
    if not entries:
        return []
    from teleop.plants.objects import SceneObject

    return [SceneObject.from_config(entry, i) for i, entry in enumerate(entries)]


def frame_run(scene: TeleopScene, log: RunLog, samples: int = 60) -> None:
    """Frame the camera on the arms at ``samples`` rows spread over the run, and their paths."""
    view = log.view()
    q1, q2, x1, x2 = (view.block(name) for name in ("q1", "q2", "x1", "x2"))
    rows = np.unique(np.linspace(0, view.rows - 1, samples).astype(int))
    hands = [scene.embed(MASTER_NODE, x1[k]) for k in rows]
    hands += [scene.embed(SLAVE_NODE, x2[k]) for k in rows]
    points = [scene.arm_points(q1[k], q2[k]) for k in rows]
    scene.frame_camera(np.vstack([*points, hands]), np.array(hands))


class LiveView:
    """Shows a running simulation at ``fps`` frames per second, paced to real time.

    Pass it as ``on_tick`` to :meth:`Simulator.run`.
    """

    def __init__(self, scene: TeleopScene, fps: float = 30.0, speed: float = 1.0):
        self.scene, self.period, self.speed = scene, 1.0 / fps, speed
        self._next = 0.0
        self._start: float | None = None

    def __call__(self, t: float, log: RunLog) -> None:
        """Draw the latest row when a frame is due; sleep to keep to real time."""
        if t < self._next:
            return
        self._next = t + self.period * self.speed
        if self._start is None:
            self._start = time.perf_counter() - t / self.speed
        show_row(self.scene, log, log.rows - 1)
        lag = self._start + t / self.speed - time.perf_counter()
        if lag > 0:
            time.sleep(lag)


def show_row(scene: TeleopScene, log: RunLog, k: int) -> None:
    """Display row k of a run's log."""
    row = log.last_row() if k == log.rows - 1 else log.data[k]
    q1, q2, x1, x2, f_e = (row[log.layout.slice(p)] for p in ("q1", "q2", "x1", "x2", "f_e"))
    scene.show(q1, q2, x1, x2, f_e)
    ghost = delayed_master(log.layout, row)
    if ghost is not None:  # the master as the slave site's controller saw it, delayed
        scene.show_ghost(ghost, SLAVE_NODE)
    poses = {name: row[log.layout.slice(grp)] for name, grp in logged_poses(log.layout).items()}
    if poses:  # the loose objects, where the run moved them
        scene.objects.place(scene.viewer, poses)


def delayed_master(layout, rows: np.ndarray) -> np.ndarray | None:
    """The delayed master's mapped position x2 + xE_delayed [m] of log row(s), or None.

    A run over a link logs the coordination error its controller saw, x1(t - delay) - x2(t)
    in the slave's task coordinates (``xE_delayed``); without a link there is none.
    """
    if "xE_delayed" not in {g.name for g in layout.groups}:
        return None
    k = layout.position_dim
    x2, xE = rows[..., layout.slice("x2")], rows[..., layout.slice("xE_delayed")]
    return x2[..., :k] + xE[..., :k]


def load_run(run_dir: str | Path) -> tuple[Scenario, RunLog]:
    """The scenario and the log of a saved run (a folder written by ``teleop run``).

    The folder is checked first (:func:`teleop.simulation.run_folder.load_run`): a missing,
    empty, truncated or damaged file is one :class:`~teleop.errors.TeleopError` line.
    """
    run = run_folder.load_run(run_dir)
    return Scenario.from_config(run.config), run.log


def check_speed(speed: float) -> None:
    """Refuse a replay speed factor that is not a finite number > 0 (``--speed``)."""
    if not (math.isfinite(speed) and speed > 0):
        raise ConfigError(f"--speed {speed:g}: give a finite speed factor > 0 (2: twice real time)")


def replay(
    scene: TeleopScene,
    log: RunLog,
    speed: float = 1.0,
    loop: bool = False,
    fps: float = 30.0,
    stop: Callable[[], bool] | None = None,
) -> int:
    """Play a log back at ``speed`` times real time; return the number of frames shown."""
    check_speed(speed)
    t = log.column("t")
    frames = 0
    while True:
        start = time.perf_counter()
        for frame_time in np.arange(t[0], t[-1] + 1e-9, speed / fps):
            k = min(int(np.searchsorted(t, frame_time)), len(t) - 1)
            show_row(scene, log, k)
            frames += 1
            lag = start + (frame_time - t[0]) / speed - time.perf_counter()
            if lag > 0:
                time.sleep(lag)
            if stop is not None and stop():
                return frames
        if not loop:
            return frames
        scene.clear_trails()
