"""`TeleopScene`: both arms in one meshcat viewer, with trails, walls and the wall force."""

from __future__ import annotations

import atexit
import html
from collections.abc import Sequence

import meshcat
import numpy as np

from teleop.environment.wall import Wall
from teleop.mapping.workspace_mapping import rotation_from_rpy
from teleop.robot.robot import Robot
from teleop.viz.arm_nodes import ArmNodes
from teleop.viz.camera import camera_position_property, side_view
from teleop.viz.contact_nodes import ForceBar, draw_walls, task_vector
from teleop.viz.object_nodes import ObjectNodes
from teleop.viz.static_window import StaticWindow
from teleop.viz.trails import Trail

MASTER_NODE, SLAVE_NODE, GHOST_TRAIL = "master", "slave", "ghost"
COLORS = {MASTER_NODE: 0x3366CC, SLAVE_NODE: 0xE67E22}  # blue master, orange slave
BACKGROUND = [0.96, 0.96, 0.96]  # light grey: neither arm's colour


def base_transform(xyz: Sequence[float], rpy: Sequence[float]) -> np.ndarray:
    """4x4 placement of a robot base in the scene from xyz [m] and roll-pitch-yaw [rad]."""
    T = np.eye(4)
    T[:3, :3] = rotation_from_rpy(rpy)
    T[:3, 3] = np.asarray(xyz, dtype=float)
    return T


def static_viewer(title: str = "teleop") -> meshcat.Visualizer:
    """A meshcat viewer that starts no server and renders to one HTML page (``static_html``)."""
    return meshcat.Visualizer(window=StaticWindow(title))


class TeleopScene:
    """One meshcat scene holding the master (blue) and the slave (orange) side by side.

    Each arm is an :class:`~teleop.viz.arm_nodes.ArmNodes`; each end-effector leaves a
    :class:`~teleop.viz.trails.Trail` (``trails["master"]``, ``trails["slave"]``), and
    ``trails["ghost"]`` is a translucent trail of the master as another site sees it (fed by
    :meth:`show_ghost`, e.g. with the delayed master position a link delivers). Walls are drawn
    where they are in the slave's task space; the wall force is a red bar while in contact
    (``force``, a :class:`~teleop.viz.contact_nodes.ForceBar`).

    Args:
        master, slave: The arms.
        master_base, slave_base: 4x4 placements of the bases in the scene.
        walls: The slave's walls, drawn in its base frame.
        viewer: A ``meshcat.Visualizer`` (default: start a server in this process; see
            :func:`static_viewer` for one that writes an HTML page instead).
        objects: The config's ``[[objects]]`` (``SceneObject``), drawn in the slave's base
            frame (``objects``, a :class:`~teleop.viz.object_nodes.ObjectNodes`).
    """

    def __init__(
        self,
        master: Robot,
        slave: Robot,
        master_base=None,
        slave_base=None,
        walls: Sequence[Wall] = (),
        viewer: meshcat.Visualizer | None = None,
        objects: Sequence = (),
    ):
        self._owns_viewer = viewer is None
        self.viewer = viewer if viewer is not None else meshcat.Visualizer()
        if self._owns_viewer:  # meshcat starts its server in a session of its own
            atexit.register(close_viewer, self.viewer)
        self.robots = {MASTER_NODE: master, SLAVE_NODE: slave}
        self.bases = {
            MASTER_NODE: np.eye(4) if master_base is None else np.asarray(master_base, float),
            SLAVE_NODE: np.eye(4) if slave_base is None else np.asarray(slave_base, float),
        }
        self._style_viewer()
        self.arms = {node: ArmNodes(arm, node, COLORS[node]) for node, arm in self.robots.items()}
        for node, arm in self.arms.items():
            arm.load(self.viewer, self.bases[node])
        self.trails = {node: Trail(self.viewer["trails"][node], COLORS[node]) for node in self.arms}
        self.trails[GHOST_TRAIL] = Trail(
            self.viewer["trails"][GHOST_TRAIL], COLORS[MASTER_NODE], opacity=0.35
        )
        draw_walls(self.viewer["walls"], walls, slave, self.bases[SLAVE_NODE])
        self.force = ForceBar(self.viewer["wall_force"], slave, self.bases[SLAVE_NODE])
        self.objects = ObjectNodes(self.viewer["objects"], objects, self.bases[SLAVE_NODE])
        self.show(master.reference_q, slave.reference_q, trail=False)
        self.frame_camera()

    def _style_viewer(self) -> None:
        """A plain light background; no origin triad (its red and blue axes look like arms)."""
        self.viewer["/Background"].set_property("top_color", BACKGROUND)
        self.viewer["/Background"].set_property("bottom_color", BACKGROUND)
        self.viewer["/Axes"].set_property("visible", False)

    def arm_points(self, q1=None, q2=None) -> np.ndarray:
        """(n, 3) joints and shape box corners of both arms at q1, q2 (default: reference) [m]."""
        out = []
        for node, q in ((MASTER_NODE, q1), (SLAVE_NODE, q2)):
            robot = self.robots[node]
            local = self.arms[node].outline(robot.reference_q if q is None else q)
            out.append(local @ self.bases[node][:3, :3].T + self.bases[node][:3, 3])
        return np.vstack(out)

    def frame_camera(
        self, points: np.ndarray | None = None, hands: np.ndarray | None = None, aspect=4 / 3
    ) -> None:
        """Face the plane both arms share and hold ``points`` (default: :meth:`arm_points`).

        ``hands`` (k, 3) are end-effector positions [m] (default: both at the reference
        posture); the camera stands on the side they reach to (see :mod:`teleop.viz.camera`).

        meshcat's orbit controls always look at the world's origin, so the scene (and the
        grid) is shifted to put the view's target there.
        """
        points = self.arm_points() if points is None else points
        if hands is None:
            hands = [self.embed(n, r.task_position(r.reference_q)) for n, r in self.robots.items()]
        bases = np.array([self.bases[MASTER_NODE][:3, 3], self.bases[SLAVE_NODE][:3, 3]])
        view = side_view(points, bases, np.array(hands), aspect=aspect)
        shift = np.eye(4)
        shift[:3, 3] = -view.target
        self.viewer.set_transform(shift)
        self.viewer["/Grid"].set_transform(shift)
        self.viewer["/Cameras/default"].set_transform(np.eye(4))
        self.viewer["/Cameras/default/rotated/<object>"].set_property(
            "position", camera_position_property(view)
        )

    def close(self) -> None:
        """Stop the meshcat server this scene started (a viewer passed in is left alone)."""
        if self._owns_viewer:
            close_viewer(self.viewer)

    def __enter__(self) -> TeleopScene:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def static_html(self) -> str:
        """The scene as it is now (animation included, if one is set) as one HTML page."""
        return self.viewer.static_html()

    def jupyter_cell(self, height: int = 480):
        """The scene inline in Jupyter, self-contained: a saved notebook still shows it."""
        from IPython.display import HTML

        doc = html.escape(self.static_html(), quote=True)
        return HTML(
            f'<iframe srcdoc="{doc}" style="width: 100%; height: {height}px; border: none">'
            "</iframe>"
        )

    @property
    def url(self) -> str | None:
        """The viewer's URL, to open in a browser (None for a static viewer)."""
        return self.viewer.url()

    def embed(self, node: str, x: np.ndarray) -> np.ndarray:
        """A task position (k,) [m] of arm ``node`` as a 3-D point in the scene [m]."""
        T = self.bases[node]
        return T[:3, :3] @ task_vector(self.robots[node], x) + T[:3, 3]

    def show(
        self, q1: np.ndarray, q2: np.ndarray, x1=None, x2=None, f_e=None, trail: bool = True
    ) -> None:
        """Display both arms at q1, q2 [rad] (logged angles accepted); trails; wall force.

        Args:
            q1: Master joint coordinates (nq, or nv as logged) [rad].
            q2: Slave joint coordinates [rad].
            x1: Master task position [m], for its trail.
            x2: Slave task position [m], for its trail and the force arrow.
            f_e: Wall force on the slave [N] (a bar, see :class:`ForceBar`).
            trail: Extend the trails.
        """
        self.arms[MASTER_NODE].draw(self.viewer, q1)
        self.arms[SLAVE_NODE].draw(self.viewer, q2)
        for node, x in ((MASTER_NODE, x1), (SLAVE_NODE, x2)):
            if trail and x is not None:
                self.trails[node].extend(self.embed(node, x))
        if x2 is not None:
            self.draw_force(self.viewer, x2, f_e)

    def show_ghost(self, x: np.ndarray, node: str = MASTER_NODE) -> None:
        """Extend the ghost trail with a master task position [m] as another site sees it.

        Args:
            x: The position, in the task coordinates of arm ``node``'s base frame [m].
            node: ``"master"`` (its own coordinates) or ``"slave"`` (mapped onto the slave,
                as the slave site's controller sees the delayed master).
        """
        self.trails[GHOST_TRAIL].extend(self.embed(node, x))

    def clear_trails(self) -> None:
        """Empty every trail (e.g. before a replay starts again)."""
        for trail in self.trails.values():
            trail.clear()

    def draw_force(self, viewer, x2: np.ndarray, f_e) -> None:
        """Place the wall-force bar; ``viewer`` is a meshcat viewer or an animation frame."""
        self.force.draw(viewer["wall_force"], x2, f_e)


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


__all__ = [
    "COLORS",
    "GHOST_TRAIL",
    "MASTER_NODE",
    "SLAVE_NODE",
    "TeleopScene",
    "base_transform",
    "close_viewer",
    "static_viewer",
]
