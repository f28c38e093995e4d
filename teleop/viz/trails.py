"""`Trail`: a polyline of scene points that grows as an arm moves, drawn at one meshcat node."""

from __future__ import annotations

import meshcat
import meshcat.geometry as g
import numpy as np

TRAIL_POINTS = 2000  # points a trail keeps (the oldest go first)


class Trail:
    """A line through the last ``max_points`` points given, redrawn when a point is added.

    Args:
        node: The meshcat node that holds the line.
        color: 0xRRGGBB.
        opacity: 1 for a solid line; below 1 a translucent one (e.g. a ghost trail).
        max_points: How many points are kept.
    """

    def __init__(
        self,
        node: meshcat.Visualizer,
        color: int,
        opacity: float = 1.0,
        max_points: int = TRAIL_POINTS,
    ):
        self.node, self.color, self.opacity, self.max_points = node, color, opacity, max_points
        self._points: list[np.ndarray] = []

    @property
    def points(self) -> np.ndarray:
        """(n, 3) the points of the trail, oldest first [m]."""
        return np.array(self._points).reshape(-1, 3)

    def extend(self, point: np.ndarray) -> None:
        """Add one scene point [m] and redraw."""
        self._points.append(np.asarray(point, dtype=float))
        del self._points[: -self.max_points]
        self._draw()

    def set_points(self, points: np.ndarray) -> None:
        """Replace the whole trail by (n, 3) points [m] (the last ``max_points``) and draw it."""
        self._points = [np.asarray(p, dtype=float) for p in np.asarray(points)[-self.max_points :]]
        self._draw()

    def clear(self) -> None:
        """Forget every point and remove the line from the scene."""
        self._points = []
        self.node.delete()

    def _draw(self) -> None:
        if len(self._points) < 2:
            return
        material = g.LineBasicMaterial(
            color=self.color, opacity=self.opacity, transparent=self.opacity < 1.0
        )
        self.node.set_object(g.Line(g.PointsGeometry(self.points.T), material))
