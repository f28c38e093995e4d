"""The viewer's camera: it faces the pair from where every point is in view."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.viz.camera import FOV_DEG, UP, side_view


def _projected(view, points, aspect):
    """Normalised picture coordinates (-1..1 inside) of points seen from the view."""
    back = view.position - view.target
    back /= np.linalg.norm(back)
    right = np.cross(-back, UP)
    right /= np.linalg.norm(right)
    up = np.cross(right, -back)
    rel = points - view.position
    depth = rel @ -back
    half = np.tan(np.radians(FOV_DEG) / 2)
    return np.column_stack([(rel @ right) / depth / (aspect * half), (rel @ up) / depth / half])


@pytest.mark.parametrize("aspect", [4 / 3, 1.0, 2.0])
def test_camera_faces_a_flat_pair_from_above_and_holds_every_point(rng, aspect):
    bases = np.array([[0.0, -0.4, 0.0], [0.0, 0.4, 0.0]])
    points = np.vstack([bases, rng.uniform([-0.1, -0.6, 0], [0.4, 0.6, 0], (200, 3))])
    view = side_view(points, bases, hands=points[-10:], aspect=aspect)
    back = (view.position - view.target) / np.linalg.norm(view.position - view.target)
    assert back @ UP > np.cos(np.radians(30))  # from above, tilted by 25 deg
    xy = _projected(view, points, aspect)
    assert np.abs(xy).max() <= 1.0 + 1e-9  # every point in view...
    assert np.abs(xy).max(axis=0).max() > 0.9  # ...and the picture filled along one axis


def test_camera_looks_at_standing_arms_from_the_side_they_reach_to(rng):
    bases = np.array([[0.0, -0.5, 0.0], [0.0, 0.5, 0.0]])
    points = np.vstack([bases, rng.uniform([-0.05, -0.7, 0], [0.3, 0.7, 1.0], (300, 3))])
    hands = np.array([[0.3, -0.5, 0.4], [0.3, 0.5, 0.4]])
    view = side_view(points, bases, hands)
    back = (view.position - view.target) / np.linalg.norm(view.position - view.target)
    assert back[0] > 0.8 and abs(back[1]) < 1e-9  # in front, across the base line
    assert 15.0 < np.degrees(np.arcsin(back @ UP)) < 35.0  # a little above
    left_right = _projected(view, bases, 4 / 3)[:, 0]
    assert left_right[0] * left_right[1] < 0  # one arm on each side of the picture
