"""`ArmNodes`: one arm as meshcat nodes, its shapes sent once, their placements at each q."""

from __future__ import annotations

import meshcat
import meshcat.geometry as g
import numpy as np
import pinocchio as pin

from teleop.robot.robot import Robot
from teleop.viz.meshes import MESH_CELL_M, mesh_geometry
from teleop.viz.robot_display import display_models, display_q


class ArmNodes:
    """One arm drawn under a meshcat node, in one colour.

    Owns a ``pin.Data`` and a ``pin.GeometryData`` of the arm's display model (the URDF's full
    model, see :mod:`teleop.viz.robot_display`). Shapes are placed by
    ``oMg = oMi(q) * jointPlacement`` (``pin.updateGeometryPlacements``), scale baked into the
    meshes so every placement is rigid (meshcat's animation tracks carry no scale).

    Args:
        robot: The arm.
        root: Name of the arm's node (its base placement goes there).
        color: RGB colour of every shape, as 0xRRGGBB.
        cell_m: Mesh-thinning cell [m] (see :mod:`teleop.viz.meshes`).
    """

    def __init__(self, robot: Robot, root: str, color: int, cell_m: float = MESH_CELL_M):
        self.robot, self.root, self.color = robot, root, color
        self._model, self._visual = display_models(robot)
        self._data = self._model.createData()
        self._geometry_data = pin.GeometryData(self._visual)
        self.shapes, self._corners = {}, {}
        for go in self._visual.geometryObjects:
            shape = mesh_geometry(go, cell_m)
            if shape is not None:
                self.shapes[go.name] = shape
                self._corners[go.name] = _box_corners(go)

    def load(self, viewer: meshcat.Visualizer, base: np.ndarray) -> None:
        """Send the arm's shapes under ``viewer[root]``, placed at ``base`` (4x4) in the scene."""
        material = g.MeshLambertMaterial(color=self.color)
        node = viewer[self.root]
        for name, shape in self.shapes.items():
            node[name].set_object(shape, material)
        node.set_transform(base)

    def placements(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """4x4 placement of each shape in the arm's base frame at q [rad] (nq, or nv as logged)."""
        robot = self.robot
        q = np.asarray(q, dtype=float)
        if robot.nq != robot.nv and len(q) == robot.nv:
            q = robot.configuration(q)
        pin.forwardKinematics(self._model, self._data, display_q(robot, q))
        pin.updateGeometryPlacements(self._model, self._data, self._visual, self._geometry_data)
        return {
            go.name: self._geometry_data.oMg[k].homogeneous
            for k, go in enumerate(self._visual.geometryObjects)
            if go.name in self.shapes
        }

    def draw(self, viewer, q: np.ndarray) -> None:
        """Place the shapes at q; ``viewer`` is a meshcat viewer or an animation frame."""
        node = viewer[self.root]
        for name, T in self.placements(q).items():
            node[name].set_transform(T)

    def outline(self, q: np.ndarray) -> np.ndarray:
        """(k, 3) the joints and the corners of every shape's bounding box at q, base frame [m]."""
        placements = self.placements(q)
        out = [np.array([self._data.oMi[j].translation for j in range(self._model.njoints)])]
        for name, T in placements.items():
            out.append(self._corners[name] @ T[:3, :3].T + T[:3, 3])
        return np.vstack(out)


def _box_corners(geometry_object: pin.GeometryObject) -> np.ndarray:
    """(8, 3) corners of a shape's bounding box in its own frame, scale included [m]."""
    geom = geometry_object.geometry
    geom.computeLocalAABB()
    lo, hi = geom.aabb_local.min_, geom.aabb_local.max_
    scale = np.asarray(geometry_object.meshScale)
    return np.array([[(lo, hi)[(k >> i) & 1][i] for i in range(3)] for k in range(8)]) * scale


def reach(robot: Robot) -> float:
    """Largest distance from the base to a frame of the arm at its reference posture [m]."""
    full, _ = display_models(robot)
    data = full.createData()
    pin.framesForwardKinematics(full, data, display_q(robot, robot.reference_q))
    return max(float(np.linalg.norm(data.oMf[k].translation)) for k in range(full.nframes))
