"""A timed reference path for the operator's hand: waypoints or a CSV of (t, x)."""

from __future__ import annotations

import bisect
from pathlib import Path

import numpy as np

from teleop.errors import ConfigError
from teleop.user_files import read_text


class ReferencePath:
    """Position x_ref(t) [m] and velocity [m/s] through timed waypoints.

    Between two waypoints the path follows a minimum-jerk profile (zero velocity and
    acceleration at each waypoint), or straight lines with ``interpolation="linear"``
    (the default for dense CSV data). Before the first waypoint it holds the first,
    after the last it holds the last.

    Args:
        times: Waypoint times (k,) [s], strictly increasing.
        points: Waypoint positions (k, m) [m].
        interpolation: ``"minjerk"`` or ``"linear"``.
    """

    def __init__(self, times, points, interpolation: str = "minjerk"):
        self.times = np.asarray(times, dtype=float)
        self.points = np.atleast_2d(np.asarray(points, dtype=float))
        if self.times.ndim != 1 or len(self.times) != len(self.points) or len(self.times) < 1:
            raise ConfigError("a reference path needs as many times as points (at least one)")
        if np.any(np.diff(self.times) <= 0):
            raise ConfigError(f"waypoint times must increase strictly, got {self.times.tolist()}")
        if interpolation not in ("minjerk", "linear"):
            raise ConfigError(
                f"interpolation {interpolation!r} is not known; use 'minjerk' or 'linear'"
            )
        self.interpolation = interpolation
        self._time_list = self.times.tolist()  # bisect on a list: no numpy call per tick
        self._deltas = np.diff(self.points, axis=0)

    @classmethod
    def from_csv(cls, path: str | Path, interpolation: str = "linear") -> ReferencePath:
        """Read a CSV with columns t, x_0, ..., x_{m-1} (a header row is allowed).

        A regular file of at most :data:`~teleop.simulation.operator_csv.OPERATOR_CSV_LIMIT`
        bytes (:func:`~teleop.user_files.read_text`).
        """
        from teleop.simulation.operator_csv import OPERATOR_CSV_LIMIT

        text = read_text(path, f"operator path {str(path)!r}", OPERATOR_CSV_LIMIT)
        data = np.genfromtxt(text.splitlines(), delimiter=",", comments="#", skip_header=0)
        data = data[~np.isnan(data).any(axis=1)] if data.ndim == 2 else data
        if data.ndim != 2 or data.shape[1] < 2:
            raise ConfigError(f"operator path {str(path)!r} needs columns t, x_0, ...")
        return cls(data[:, 0], data[:, 1:], interpolation)

    @property
    def dim(self) -> int:
        """Dimension of the path's points."""
        return self.points.shape[1]

    def shifted(self, offset: np.ndarray) -> ReferencePath:
        """The same path moved by ``offset`` [m]."""
        return ReferencePath(self.times, self.points + offset, self.interpolation)

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Reference position [m] and velocity [m/s] at time t [s]."""
        ts, ps = self._time_list, self.points
        if t <= ts[0] or len(ts) == 1:
            return ps[0].copy(), np.zeros(self.dim)
        if t >= ts[-1]:
            return ps[-1].copy(), np.zeros(self.dim)
        k = bisect.bisect_right(ts, t) - 1
        span = ts[k + 1] - ts[k]
        s = (t - ts[k]) / span
        if self.interpolation == "linear":
            blend, rate = s, 1.0 / span
        else:
            blend = s**3 * (10 - 15 * s + 6 * s**2)
            rate = 30 * s**2 * (1 - s) ** 2 / span
        delta = self._deltas[k]
        return ps[k] + blend * delta, rate * delta
