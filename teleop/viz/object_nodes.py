"""The config's ``[[objects]]`` in the scene: boxes, spheres, cylinders, planes at the slave.

Each object is a node ``objects/<name>`` placed in the slave's base frame (the frame the
objects are configured in, the MuJoCo plant's world; ``docs/mujoco.md``) under the node
``objects``, which carries the slave's base placement, as the arms' nodes do. Its geometry
sits in the child ``shape`` with a fixed offset: meshcat's cylinder lies along y, MuJoCo's
along z; a plane is a thin 4 m square whose top face is the plane z = 0.

A loose object's pose is logged per tick as the group ``pose_<name>`` (position [m] in the
slave's base frame, then MuJoCo's (w, x, y, z) quaternion); :meth:`ObjectNodes.place` moves
the node there (a live view, a replay, an animation frame).
"""

from __future__ import annotations

from collections.abc import Sequence

import meshcat
import meshcat.geometry as g
import numpy as np
import pinocchio as pin

from teleop.simulation.log_layout import POSE_PREFIX

PLANE_SIZE_M, PLANE_THICKNESS_M = 4.0, 0.002


def pose_transform(pose: np.ndarray) -> np.ndarray:
    """4x4 placement from a logged pose: position (3,) [m], quaternion (w, x, y, z)."""
    pose = np.asarray(pose, dtype=float)
    w, x, y, z = pose[3:7]
    T = np.eye(4)
    T[:3, :3] = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
    T[:3, 3] = pose[:3]
    return T


def configured_transform(obj) -> np.ndarray:
    """4x4 placement of an object (``SceneObject``) at its configured pos [m], rpy [rad]."""
    T = np.eye(4)
    T[:3, :3] = pin.rpy.rpyToMatrix(np.asarray(obj.rpy, dtype=float))
    T[:3, 3] = obj.pos
    return T


def shape_of(obj) -> tuple[g.Geometry, np.ndarray]:
    """The meshcat geometry of an object and its fixed 4x4 offset in the object's frame."""
    offset = np.eye(4)
    if obj.kind == "box":
        return g.Box(list(obj.size)), offset
    if obj.kind == "sphere":
        return g.Sphere(obj.size[0]), offset
    if obj.kind == "cylinder":  # meshcat's axis is y; turn it onto z
        offset[:3, :3] = pin.rpy.rpyToMatrix(np.array([np.pi / 2, 0.0, 0.0]))
        return g.Cylinder(obj.size[1], obj.size[0]), offset
    offset[2, 3] = -PLANE_THICKNESS_M / 2  # a plane: solid below z = 0
    return g.Box([PLANE_SIZE_M, PLANE_SIZE_M, PLANE_THICKNESS_M]), offset


def material_of(rgba: Sequence[float]) -> g.MeshLambertMaterial:
    """A meshcat material of an RGBA colour (entries in [0, 1]; alpha below 1: translucent)."""
    r, gr, b, a = (float(c) for c in rgba)
    color = (int(round(255 * r)) << 16) | (int(round(255 * gr)) << 8) | int(round(255 * b))
    return g.MeshLambertMaterial(color=color, opacity=a, transparent=a < 1.0)


class ObjectNodes:
    """The objects drawn under ``node``, at their configured poses in the slave's base frame.

    Args:
        node: The parent node (``objects``); it gets the slave's base placement.
        objects: The objects (``SceneObject``: kind, size, pos, rpy, rgba, name, loose).
        base: 4x4 placement of the slave's base in the scene.

    Attributes:
        names: The objects' names, in order.
        loose: The names of the loose objects (those with a mass).
    """

    root = "objects"

    def __init__(self, node: meshcat.Visualizer, objects: Sequence, base: np.ndarray):
        self.names = tuple(obj.name for obj in objects)
        self.loose = tuple(obj.name for obj in objects if obj.loose)
        node.set_transform(np.asarray(base, dtype=float))
        for obj in objects:
            geometry, offset = shape_of(obj)
            node[obj.name]["shape"].set_object(geometry, material_of(obj.rgba))
            node[obj.name]["shape"].set_transform(offset)
            node[obj.name].set_transform(configured_transform(obj))

    def place(self, viewer, poses: dict[str, np.ndarray]) -> None:
        """Move objects to logged poses; ``viewer`` is a meshcat viewer or an animation frame."""
        node = viewer[self.root]
        for name, pose in poses.items():
            node[name].set_transform(pose_transform(pose))


def logged_poses(layout) -> dict[str, str]:
    """Object name -> its pose group, for each ``pose_<name>`` group of a log layout."""
    return {
        grp.name[len(POSE_PREFIX) :]: grp.name
        for grp in layout.groups
        if grp.name.startswith(POSE_PREFIX) and grp.size == 7
    }
