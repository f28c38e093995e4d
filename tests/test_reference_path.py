"""Operator paths: timed waypoints, minimum-jerk and linear, and CSV files."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.errors import ConfigError
from teleop.operator import ImpedanceOperator, ReferencePath


def test_minjerk_passes_through_waypoints_at_rest():
    path = ReferencePath([0.0, 2.0, 4.0], [[0.0, 0.0], [1.0, 2.0], [1.0, 0.0]])
    for t, p in [(0.0, [0, 0]), (2.0, [1, 2]), (4.0, [1, 0]), (9.0, [1, 0])]:
        x, v = path(t)
        np.testing.assert_allclose(x, p, atol=1e-12)
        np.testing.assert_allclose(v, 0.0, atol=1e-12)


def test_velocity_is_the_derivative_of_position():
    path = ReferencePath([0.0, 1.5], [[0.0], [0.3]])
    h = 1e-6
    for t in (0.2, 0.75, 1.3):
        fd = (path(t + h)[0] - path(t - h)[0]) / (2 * h)
        np.testing.assert_allclose(path(t)[1], fd, atol=1e-7)


def test_csv_path_interpolates_linearly(tmp_path):
    f = tmp_path / "path.csv"
    f.write_text("t,x,y\n0,0,0\n1,0.1,0.2\n")
    x, v = ReferencePath.from_csv(f)(0.5)
    np.testing.assert_allclose(x, [0.05, 0.1])
    np.testing.assert_allclose(v, [0.1, 0.2])


def test_times_must_increase():
    with pytest.raises(ConfigError, match="increase"):
        ReferencePath([0.0, 0.0], [[0.0], [1.0]])


def test_impedance_pulls_toward_the_reference():
    op = ImpedanceOperator(ReferencePath([0.0], [[0.1, 0.0]]), 50.0, 2.0)
    np.testing.assert_allclose(op.force(0.0, np.zeros(2), np.array([0.0, 0.1])), [5.0, -0.2])
