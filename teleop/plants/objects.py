"""Objects in the slave's world for the MuJoCo plant: boxes, spheres, cylinders, planes, walls.

An object is placed in the slave's base frame (the frame the slave's task coordinates and
the ``[[walls]]`` live in). Without a mass it is fixed in the world; with ``mass_kg`` it is
loose (a free joint) and is pushed around by the arm. A spring-damper :class:`Wall` becomes
one box geom whose faces lie on the wall's planes (``docs/mujoco.md``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from teleop.configs.objects_config import ObjectConfig
from teleop.environment.wall import Wall
from teleop.errors import ConfigError

_GEOM = {
    "box": mujoco.mjtGeom.mjGEOM_BOX,
    "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
    "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
    "plane": mujoco.mjtGeom.mjGEOM_PLANE,
}
#: Half-depth [m] of the box that stands for a wall, behind its faces.
WALL_DEPTH_M = 1.0


@dataclass(frozen=True)
class SceneObject:
    """A rigid object: shape, pose in the slave's base frame, friction, optional mass.

    Attributes:
        kind: ``"box"``, ``"sphere"``, ``"cylinder"`` or ``"plane"`` (the plane z = 0 of its
            frame, solid below, infinite).
        size: Box edge lengths (3,), sphere radius (1,), cylinder radius and length (2,) [m].
        pos: Position of the centre [m].
        rpy: Orientation as roll, pitch, yaw [rad].
        friction: Sliding, torsional and rolling friction coefficients (MuJoCo's).
        mass_kg: None for a fixed object; a mass [kg] makes it loose (free joint).
        name: Geom (and body) name.
        rgba: Colour for viewers.
    """

    kind: str
    size: tuple[float, ...] = ()
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    friction: tuple[float, float, float] = (1.0, 0.005, 0.0001)
    mass_kg: float | None = None
    name: str = "object"
    rgba: tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0)

    @classmethod
    def from_config(cls, entry: ObjectConfig, index: int = 0) -> SceneObject:
        """Build from one checked ``[[objects]]`` table (the ``index``-th: its default name)."""
        friction = entry.friction if isinstance(entry.friction, list) else [entry.friction]
        return cls(
            kind=entry.type,
            size=tuple(entry.size),
            pos=tuple(entry.pos),
            rpy=tuple(entry.rpy),
            friction=tuple(friction) + cls.friction[len(friction) :],
            mass_kg=entry.mass_kg,
            name=entry.name or f"{entry.type}{index}",
            rgba=tuple(entry.rgba),
        )

    @property
    def loose(self) -> bool:
        """Whether the object moves (has a mass, hence a free joint)."""
        return self.mass_kg is not None

    def half_sizes(self) -> list[float]:
        """MuJoCo's geom size: half edges (box), radius (sphere), radius and half length."""
        if self.kind == "box":
            return [s / 2 for s in self.size]
        if self.kind == "cylinder":
            return [self.size[0], self.size[1] / 2]
        if self.kind == "plane":
            return [0.0, 0.0, 1.0]  # infinite
        return list(self.size)

    def add_to(self, spec: mujoco.MjSpec) -> None:
        """Add the object to the spec's world: a static geom, or a body on a free joint."""
        quat = mj_quat(pin.rpy.rpyToMatrix(np.array(self.rpy)))
        if self.loose:
            body = spec.worldbody.add_body(name=self.name, pos=list(self.pos), quat=quat)
            body.add_freejoint(name=f"{self.name}_free")
            geom = body.add_geom(name=self.name)
            geom.mass = self.mass_kg
        else:
            geom = spec.worldbody.add_geom(name=self.name, pos=list(self.pos), quat=quat)
        geom.type = _GEOM[self.kind]
        geom.size[: len(self.half_sizes())] = self.half_sizes()
        geom.friction = list(self.friction)
        geom.rgba = list(self.rgba)
        geom.contype, geom.conaffinity = 1, 1


def wall_box(wall: Wall, axes: Sequence[int], inset_m: float = 0.0, index: int = 0) -> SceneObject:
    """The box that stands for a spring-damper wall (a convex region of planes).

    The faces' normals must be mutually orthogonal (at most three): the box's axes are
    the normals, each face lies on its plane moved ``inset_m`` into the solid (the radius of
    the sphere that touches it, so that contact starts where the spring wall's does), and
    the box reaches ``2 WALL_DEPTH_M`` behind it; along axes without a face it spans
    ``WALL_DEPTH_M`` either side of the origin.

    Args:
        wall: The wall; its points and normals live on the task's position axes.
        axes: Which of x, y, z (0, 1, 2) the wall's coordinates are.
        inset_m: How far each face moves into the solid [m].
        index: The wall's index, for its name and messages.
    """
    normals = np.zeros((len(wall.normals), 3))
    points = np.zeros((len(wall.points), 3))
    normals[:, list(axes)], points[:, list(axes)] = wall.normals, wall.points
    gram = normals @ normals.T
    if len(normals) > 3 or not np.allclose(gram, np.eye(len(normals)), atol=1e-9):
        raise ConfigError(
            f"walls[{index}]: with plant 'mujoco' a wall becomes a box, so its face normals must "
            "be mutually orthogonal (at most three); split it into several [[walls]] or give "
            "the solid as [[objects]]"
        )
    # A box is symmetric, so any right-handed frame whose axes are the normals will do.
    rotation = _complete_basis(normals).T  # columns: the box axes in world coordinates
    centre = sum(
        ((n @ p - inset_m) - WALL_DEPTH_M) * n for n, p in zip(normals, points, strict=True)
    )
    return SceneObject(
        kind="box",
        size=(2 * WALL_DEPTH_M,) * 3,
        pos=tuple(centre),
        rpy=tuple(pin.rpy.matrixToRpy(rotation)),
        name=f"wall{index}",
        rgba=(0.8, 0.3, 0.3, 0.4),
    )


def _complete_basis(normals: np.ndarray) -> np.ndarray:
    """Rows: the given orthonormal vectors, completed to a right-handed orthonormal basis."""
    rows = list(normals)
    for axis in np.eye(3):
        if len(rows) == 3:
            break
        candidate = axis - sum((axis @ r) * r for r in rows)
        if np.linalg.norm(candidate) > 1e-6:
            rows.append(candidate / np.linalg.norm(candidate))
    basis = np.array(rows)
    if np.linalg.det(basis) < 0:
        basis[-1] = -basis[-1]  # flips one box axis: the same box
    return basis


def mj_quat(rotation: np.ndarray) -> list[float]:
    """MuJoCo's (w, x, y, z) quaternion of a rotation matrix."""
    x, y, z, w = pin.Quaternion(rotation).coeffs()
    return [w, x, y, z]
