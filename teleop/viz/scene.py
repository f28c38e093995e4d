"""`TeleopScene`: both arms in one meshcat viewer, with trails, walls and the wall force."""

from __future__ import annotations

import atexit
import base64
import re
from collections.abc import Sequence

import meshcat
import meshcat.geometry as g
import meshcat.transformations as tf
import numpy as np
import pinocchio as pin
from pinocchio.visualize import MeshcatVisualizer

from teleop.environment.wall import Wall
from teleop.mapping.workspace_mapping import rotation_from_rpy
from teleop.robot.robot import Robot

MASTER_NODE, SLAVE_NODE = "master", "slave"
TRAIL_POINTS = 2000


def base_transform(xyz: Sequence[float], rpy: Sequence[float]) -> np.ndarray:
    """4x4 placement of a robot base in the scene from xyz [m] and roll-pitch-yaw [rad]."""
    T = np.eye(4)
    T[:3, :3] = rotation_from_rpy(rpy)
    T[:3, 3] = np.asarray(xyz, dtype=float)
    return T


class TeleopScene:
    """One meshcat scene holding the master and the slave side by side.

    Each arm is a Pinocchio ``MeshcatVisualizer`` (its own ``rootNodeName``) on one shared
    viewer; each end-effector leaves a trail; walls are drawn where they are in the slave's
    task space; the wall force is an arrow (a red segment) while in contact.

    Args:
        master, slave: The arms.
        master_base, slave_base: 4x4 placements of the bases in the scene.
        walls: The slave's walls, drawn in its base frame.
        viewer: An existing ``meshcat.Visualizer`` (default: start a server in this process).
    """

    def __init__(
        self,
        master: Robot,
        slave: Robot,
        master_base=None,
        slave_base=None,
        walls: Sequence[Wall] = (),
        viewer: meshcat.Visualizer | None = None,
    ):
        self._owns_viewer = viewer is None
        self.viewer = viewer if viewer is not None else meshcat.Visualizer()
        if self._owns_viewer:  # meshcat starts its server in a session of its own
            atexit.register(close_viewer, self.viewer)
        self.robots = {MASTER_NODE: master, SLAVE_NODE: slave}
        self.bases = {
            MASTER_NODE: np.eye(4) if master_base is None else master_base,
            SLAVE_NODE: np.eye(4) if slave_base is None else slave_base,
        }
        self.visualizers = {}
        for node, robot in self.robots.items():
            full, visual = robot.display_models()
            viz = MeshcatVisualizer(full, visual.copy(), visual)
            viz.initViewer(viewer=self.viewer)
            viz.loadViewerModel(rootNodeName=node)
            self.viewer[node].set_transform(self.bases[node])
            self.visualizers[node] = viz
        self._trails = {node: [] for node in self.robots}
        for k, wall in enumerate(walls):
            self._draw_wall(k, wall)
        self.frame_camera()

    def frame_camera(self, distance: float | None = None) -> None:
        """Look at both bases from above and in front, from ``distance`` [m] (default: fit)."""
        centre = 0.5 * (self.bases[MASTER_NODE][:3, 3] + self.bases[SLAVE_NODE][:3, 3])
        if distance is None:
            spread = np.linalg.norm(self.bases[MASTER_NODE][:3, 3] - centre)
            reach = max(_reach(r) for r in self.robots.values())
            distance = 1.2 * (spread + reach) + 0.1
        self.viewer["/Cameras/default"].set_transform(tf.translation_matrix(centre))
        # the camera's own frame is y-up: x right, y up, z towards the viewer (-y in the world)
        self.viewer["/Cameras/default/rotated/<object>"].set_property(
            "position", [0.0, 0.8 * distance, 0.9 * distance]
        )

    def close(self) -> None:
        """Stop the meshcat server this scene started (a viewer passed in is left alone)."""
        if self._owns_viewer:
            close_viewer(self.viewer)

    def __enter__(self) -> TeleopScene:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def jupyter_cell(self, height: int = 400):
        """The scene as an inline cell for Jupyter (an iframe on the viewer)."""
        return self.viewer.jupyter_cell(height=height)

    @property
    def url(self) -> str:
        """The viewer's URL, to open in a browser."""
        return self.viewer.url()

    def _embed(self, robot: Robot, x: np.ndarray) -> np.ndarray:
        """A task position (k,) [m] as a 3-D point in the robot's base frame."""
        p = np.zeros(3)
        p[robot.task.position_rows] = x[: len(robot.task.position_rows)]
        return p

    def _world(self, node: str, p: np.ndarray) -> np.ndarray:
        T = self.bases[node]
        return T[:3, :3] @ p + T[:3, 3]

    def _draw_wall(self, k: int, wall: Wall) -> None:
        slave = self.robots[SLAVE_NODE]
        for f, (point, normal) in enumerate(zip(wall.points, wall.normals, strict=True)):
            p, n = self._embed(slave, point), self._embed(slave, normal)
            R = _rotation_z_to(n)
            T = np.eye(4)
            T[:3, :3] = self.bases[SLAVE_NODE][:3, :3] @ R
            T[:3, 3] = self._world(SLAVE_NODE, p - 0.005 * n)
            node = self.viewer["walls"][f"wall{k}_face{f}"]
            node.set_object(
                g.Box([0.6, 0.6, 0.01]),
                g.MeshLambertMaterial(color=0x888888, opacity=0.35, transparent=True),
            )
            node.set_transform(T)

    def show(
        self, q1: np.ndarray, q2: np.ndarray, x1=None, x2=None, f_e=None, trail: bool = True
    ) -> None:
        """Display both arms at q1, q2 [rad] (logged angles accepted); trails; wall force.

        Args:
            q1: Master joint coordinates (nq, or nv as logged) [rad].
            q2: Slave joint coordinates [rad].
            x1: Master task position [m], for its trail.
            x2: Slave task position [m], for its trail and the force arrow.
            f_e: Wall force [N] (an arrow of 0.2 m/N while non-zero).
            trail: Extend the trails.
        """
        for node, q, x in ((MASTER_NODE, q1, x1), (SLAVE_NODE, q2, x2)):
            robot = self.robots[node]
            if robot.nq != robot.nv and len(q) == robot.nv:
                q = robot.configuration(q)
            self.visualizers[node].display(robot.display_q(q))
            if trail and x is not None:
                self._extend_trail(node, self._world(node, self._embed(robot, x)))
        if x2 is not None:
            self._draw_force(x2, f_e)

    def _extend_trail(self, node: str, point: np.ndarray) -> None:
        points = self._trails[node]
        points.append(point)
        del points[:-TRAIL_POINTS]
        if len(points) >= 2:
            color = 0x3366CC if node == MASTER_NODE else 0xE67E22
            self.viewer["trails"][node].set_object(
                g.Line(g.PointsGeometry(np.array(points).T), g.LineBasicMaterial(color=color))
            )

    def _draw_force(self, x2: np.ndarray, f_e) -> None:
        node = self.viewer["wall_force"]
        if f_e is None or not np.any(f_e):
            node.set_property("visible", False)
            return
        slave = self.robots[SLAVE_NODE]
        start = self._world(SLAVE_NODE, self._embed(slave, x2))
        end = start + self.bases[SLAVE_NODE][:3, :3] @ self._embed(slave, 0.2 * np.asarray(f_e))
        node.set_object(
            g.Line(
                g.PointsGeometry(np.array([start, end]).T),
                g.LineBasicMaterial(color=0xFF0000, linewidth=4),
            )
        )
        node.set_property("visible", True)

    def node_paths(self) -> list[str]:
        """Paths of the scene's top-level nodes that hold the robots."""
        return [f"/meshcat/{node}" for node in self.robots]

    def served_paths(self) -> set[str]:
        """Node paths the meshcat server holds (read back from the server's scene)."""
        html = self.viewer.static_html()
        found = set()
        for blob in re.findall(r"base64,([A-Za-z0-9+/=]+)", html):
            raw = base64.b64decode(blob)
            for path in re.findall(rb"/meshcat/[A-Za-z0-9_/.\-]+", raw):
                found.add(path.decode())
        return found


def close_viewer(viewer: meshcat.Visualizer) -> None:
    """Stop the server process a ``meshcat.Visualizer()`` started.

    meshcat 0.3.2's own ``Visualizer.close`` fails (its window has no ``close``).
    """
    proc = getattr(viewer.window, "server_proc", None)
    if proc is not None and proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except Exception:  # a server that ignores SIGTERM
            proc.kill()


def _reach(robot: Robot) -> float:
    """Distance from the base to the end-effector frame at the reference posture [m]."""
    full, _ = robot.display_models()
    data = full.createData()
    pin.framesForwardKinematics(full, data, robot.display_q(robot.reference_q))
    return max(float(np.linalg.norm(data.oMf[k].translation)) for k in range(full.nframes))


def _rotation_z_to(n: np.ndarray) -> np.ndarray:
    """A rotation taking +Z onto the unit vector n."""
    z = np.array([0.0, 0.0, 1.0])
    n = n / np.linalg.norm(n)
    axis = np.cross(z, n)
    s, c = np.linalg.norm(axis), float(z @ n)
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    return pin.exp3(axis / s * np.arctan2(s, c))


__all__ = ["MASTER_NODE", "SLAVE_NODE", "TeleopScene", "base_transform", "tf"]
