"""The operator's steady circle: starts at rest at the hand's start, smooth, steady speed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.errors import ConfigError
from teleop.operator.circle_path import CirclePath
from teleop.simulation import Scenario


def test_circle_starts_at_rest_at_the_start_point():
    path = CirclePath(np.array([0.1, -0.2, 0.3]), 0.02, 0.2, axes=(0, 2), ramp_s=2.0)
    x, v = path(0.0)
    assert np.allclose(x, [0.1, -0.2, 0.3]) and np.allclose(v, 0.0)


def test_velocity_is_the_derivative_of_the_position_through_the_ramp_and_after():
    path = CirclePath(np.zeros(2), 0.02, 0.2, ramp_s=2.0)
    h = 1e-6
    for t in (0.3, 1.0, 1.999, 2.0, 2.5, 17.3):
        numeric = (path(t + h)[0] - path(t - h)[0]) / (2 * h)
        assert np.allclose(path(t)[1], numeric, atol=1e-8)


def test_after_the_ramp_the_hand_circles_at_the_steady_speed_around_the_center():
    r, f = 0.02, 0.2
    path = CirclePath(np.array([0.05, 0.0]), r, f, ramp_s=2.0)
    for t in np.linspace(2.0, 30.0, 57):
        x, v = path(t)
        assert np.linalg.norm(x - path.center) == pytest.approx(r, abs=1e-15)
        assert np.linalg.norm(v) == pytest.approx(2 * math.pi * f * r, rel=1e-12)
    assert path.phase(7.0)[0] - path.phase(2.0)[0] == pytest.approx(2 * math.pi)  # 1 turn / 5 s


def test_bad_axes_are_refused_with_the_valid_range():
    with pytest.raises(ConfigError, match="below 2"):
        CirclePath(np.zeros(2), 0.02, 0.2, axes=(0, 2))


def test_a_config_circle_outside_the_task_is_refused_in_one_line():
    config = PairConfig.load("paper_circle").with_overrides(
        {"operator.circle.axes": [0, 2], "duration_s": 1.0}
    )
    with pytest.raises(ConfigError, match="operator.circle.axes") as err:
        Scenario.from_config(config)
    assert "\n" not in str(err.value)
