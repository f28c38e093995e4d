"""Where the camera goes: facing the plane both arms share, far enough to hold every point.

The two bases stand on a line (direction u). Of the directions orthogonal to u, the one along
which the arms' points spread least is the normal n of the plane they share (a planar pair:
the vertical; two upright arms side by side: the horizontal facing them). The camera looks
along -n, tilted by ``elevation_deg`` towards the world's up (a top view is tilted towards
the side the arms reach), so the arms stand side by side and neither hides the other. The
distance D is the smallest at which every point p (relative to the target, with coordinates
a, b across the picture and c towards the camera) is inside the view with a margin m:
``D >= c + m |a| / tan(fov_h / 2)`` and ``D >= c + m |b| / tan(fov_v / 2)``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

FOV_DEG = 75.0  # meshcat's default camera: vertical field of view [deg]
UP = np.array([0.0, 0.0, 1.0])


class CameraView(NamedTuple):
    """Target and camera position in the scene [m]; the picture's up is the world's +z."""

    target: np.ndarray
    position: np.ndarray


def shared_plane_normal(points: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Unit normal of the best-fitting plane through ``points`` (n, 3) that contains ``u``."""
    u = u / np.linalg.norm(u)
    helper = UP if abs(u @ UP) < 0.9 else np.array([1.0, 0.0, 0.0])
    e1 = np.cross(u, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(u, e1)
    centred = points - points.mean(axis=0)
    coords = centred @ np.column_stack([e1, e2])
    w, v = np.linalg.eigh(coords.T @ coords)
    return v[0, 0] * e1 + v[1, 0] * e2  # eigh sorts ascending: the least-spread direction


def side_view(
    points: np.ndarray,
    bases: np.ndarray,
    hands: np.ndarray,
    aspect: float = 4.0 / 3.0,
    elevation_deg: float = 25.0,
    margin: float = 1.08,
) -> CameraView:
    """The camera that frames ``points`` facing the plane the two ``bases`` (2, 3) share.

    Args:
        points: (n, 3) scene points that must be in view [m] (joints, shapes, trails).
        bases: (2, 3) the master's and the slave's base positions [m].
        hands: (k, 3) end-effector positions [m]: the camera stands on the side they reach to.
        aspect: Width over height of the picture.
        elevation_deg: Tilt of the view direction out of the plane's normal [deg].
        margin: How much larger than the points' extent the view is (1: edge to edge).
    """
    points = np.asarray(points, dtype=float)
    u = bases[1] - bases[0]
    if np.linalg.norm(u) < 1e-9:
        u = np.array([0.0, 1.0, 0.0])
    reach_side = np.asarray(hands, dtype=float).mean(axis=0) - bases.mean(axis=0)
    d = _view_direction(points, reach_side, u, np.radians(elevation_deg))
    right = np.cross(-d, UP)
    right /= np.linalg.norm(right)
    up = np.cross(right, -d)
    a, b = points @ right, points @ up
    target = points.mean(axis=0)
    target = target + right * (0.5 * (a.min() + a.max()) - target @ right)
    target = target + up * (0.5 * (b.min() + b.max()) - target @ up)
    rel = points - target
    half_v = np.tan(np.radians(FOV_DEG) / 2)
    half_h = aspect * half_v
    c = rel @ d
    need = np.maximum(np.abs(rel @ right) / half_h, np.abs(rel @ up) / half_v) * margin + c
    return CameraView(target, target + float(need.max()) * d)


def _view_direction(points, reach_side, u, tilt: float) -> np.ndarray:
    """Unit vector from the target to the camera (see the module's docstring)."""
    n = shared_plane_normal(points, u)
    if abs(n @ UP) > 0.7:  # a flat shared plane: from above, from behind the bases
        n = n if n @ UP > 0 else -n
        behind = -np.cross(n, u / np.linalg.norm(u))
        behind = behind if behind @ reach_side <= 0 else -behind
        d = np.cos(tilt) * n + np.sin(tilt) * behind
    else:  # a standing shared plane: from the side the arms reach to, a little above
        n = n if n @ reach_side >= 0 else -n
        d = np.cos(tilt) * n + np.sin(tilt) * UP
    return d / np.linalg.norm(d)


def camera_position_property(view: CameraView) -> list[float]:
    """The camera's ``position`` property in meshcat's y-up camera frame, relative to target.

    meshcat's ``/Cameras/default/rotated`` frame is the world turned by +90 deg about x, so a
    world offset (x, y, z) is (x, z, -y) there.
    """
    x, y, z = view.position - view.target
    return [float(x), float(z), float(-y)]
