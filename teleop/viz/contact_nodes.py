"""The slave's surroundings in the scene: its walls as slabs and the wall force as a bar."""

from __future__ import annotations

from collections.abc import Sequence

import meshcat
import meshcat.geometry as g
import numpy as np
import pinocchio as pin

from teleop.robot.robot import Robot

FORCE_COLOR = 0xFF0000
FORCE_SCALE_M_PER_N = 0.2  # length of the wall-force bar per newton [m/N]
WALL_COLOR = 0x888888


def task_vector(robot: Robot, x: np.ndarray) -> np.ndarray:
    """A task-space position or direction (k,) of ``robot`` as a 3-D vector in its base frame."""
    rows = robot.task.position_rows
    p = np.zeros(3)
    p[rows] = np.asarray(x)[: len(rows)]
    return p


def draw_walls(node: meshcat.Visualizer, walls: Sequence, slave: Robot, base: np.ndarray) -> None:
    """Each face of each wall as a translucent slab under ``node``.

    A slab is 0.6 m across the task's axes and 0.06 m out of them for a planar task, its
    outer side on the face's plane, in the slave's base frame placed at ``base`` (4x4).
    """
    rows = slave.task.position_rows
    for k, wall in enumerate(walls):
        for f, (point, normal) in enumerate(zip(wall.points, wall.normals, strict=True)):
            _draw_face(node[f"wall{k}_face{f}"], slave, base, point, normal, len(rows))


def _draw_face(node, slave: Robot, base, point, normal, axes: int) -> None:
    n = task_vector(slave, normal)
    n /= np.linalg.norm(n)
    T = np.eye(4)
    T[:3, :3] = base[:3, :3] @ _face_frame(n, slave.task.position_rows)
    T[:3, 3] = base[:3, :3] @ (task_vector(slave, point) - 0.005 * n) + base[:3, 3]
    node.set_object(
        g.Box([0.6, 0.6 if axes == 3 else 0.06, 0.01]),
        g.MeshLambertMaterial(color=WALL_COLOR, opacity=0.35, transparent=True),
    )
    node.set_transform(T)


class ForceBar:
    """The wall force as a red bar from the slave's end-effector, ``FORCE_SCALE_M_PER_N`` long.

    The bar is a unit box along +z under ``node``; its placement turns +z onto the force and
    scales z by the length (an animation frame carries the length as a scale track).

    Args:
        node: The bar's meshcat node.
        slave: The arm the force acts on.
        base: 4x4 placement of the slave's base in the scene.
    """

    def __init__(self, node: meshcat.Visualizer, slave: Robot, base: np.ndarray):
        self.slave, self.base = slave, base
        shaft = node["shaft"]
        shaft.set_object(g.Box([0.008, 0.008, 1.0]), g.MeshLambertMaterial(color=FORCE_COLOR))
        shaft.set_transform(np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1.0]]))
        node.set_transform(np.diag([1.0, 1.0, 1e-6, 1.0]))  # no force yet

    def pose(self, x2: np.ndarray, f_e) -> tuple[np.ndarray, float]:
        """Rigid 4x4 placement (+z along the force) and length [m] of the bar.

        It starts at the slave's end-effector x2 [m]; its length is |f_e| [N] times
        ``FORCE_SCALE_M_PER_N`` (1e-6 m, a dot hidden in the hand, without contact).
        """
        R = self.base[:3, :3]
        f = np.zeros(3) if f_e is None else task_vector(self.slave, f_e)
        arrow = R @ (FORCE_SCALE_M_PER_N * f)
        length = float(np.linalg.norm(arrow))
        T = np.eye(4)
        T[:3, 3] = R @ task_vector(self.slave, x2) + self.base[:3, 3]
        if length < 1e-9:
            return T, 1e-6
        T[:3, :3] = rotation_z_to(arrow)
        return T, length

    def draw(self, node, x2: np.ndarray, f_e) -> None:
        """Place the bar at ``node``: a meshcat viewer's node or an animation frame's."""
        T, length = self.pose(x2, f_e)
        if isinstance(node, meshcat.Visualizer):
            node.set_transform(T @ np.diag([1.0, 1.0, length, 1.0]))
        else:  # an animation frame carries position and rotation; the scale is a track
            node.set_transform(T)
            node.set_property("scale", "vector3", [1.0, 1.0, length])


def _face_frame(n: np.ndarray, rows) -> np.ndarray:
    """Columns: x along the face within the task's axes, y = z x x, z the unit normal n."""
    tangents = [np.eye(3)[r] - n * n[r] for r in rows]
    x = max(tangents, key=np.linalg.norm)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(n, x), n])


def rotation_z_to(n: np.ndarray) -> np.ndarray:
    """A rotation taking +Z onto the direction of n."""
    z = np.array([0.0, 0.0, 1.0])
    n = n / np.linalg.norm(n)
    axis = np.cross(z, n)
    s, c = np.linalg.norm(axis), float(z @ n)
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    return pin.exp3(axis / s * np.arctan2(s, c))
