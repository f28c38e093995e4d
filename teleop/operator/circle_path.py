"""A steady circle for the operator's hand, started from rest without a jump."""

from __future__ import annotations

import math

import numpy as np

from teleop.errors import ConfigError


class CirclePath:
    """x_ref(t) = c + r (cos phi(t) e_a + sin phi(t) e_b) [m], through the start point.

    The center is c = x0 - r e_a, so the path starts at x0 (phi = 0). The phase rate rises
    from 0 to omega = 2 pi f over ``ramp_s`` with the minimum-jerk blend b(s) = 10 s^3 -
    15 s^4 + 6 s^5: phi(t) = omega T (5/2 s^4 - 3 s^5 + s^6), s = t / T, for t < T, then
    phi(t) = omega (T / 2 + t - T): no jump in position, velocity or acceleration.

    Args:
        start: x0, the hand's start (k,) [m].
        radius_m: r [m].
        frequency_hz: f, turns per second of the steady circle [Hz].
        axes: Indices (a, b) of the plane's coordinates in x.
        ramp_s: T, the time to reach the steady rate [s] (0: at once).
    """

    def __init__(
        self,
        start: np.ndarray,
        radius_m: float,
        frequency_hz: float,
        axes: tuple[int, int] = (0, 1),
        ramp_s: float = 1.0,
    ):
        self.start = np.asarray(start, dtype=float).copy()
        a, b = axes
        if not (0 <= a < len(self.start) and 0 <= b < len(self.start) and a != b):
            raise ConfigError(
                f"circle axes {list(axes)} must be two different indices below {len(self.start)}"
            )
        self.radius_m, self.omega = float(radius_m), 2.0 * math.pi * float(frequency_hz)
        self.axes, self.ramp_s = (a, b), float(ramp_s)
        self.center = self.start.copy()
        self.center[a] -= self.radius_m

    @property
    def dim(self) -> int:
        """Dimension of the path's points."""
        return len(self.start)

    def phase(self, t: float) -> tuple[float, float]:
        """phi(t) [rad] and its rate [rad/s]."""
        T, w = self.ramp_s, self.omega
        if t <= 0.0:
            return 0.0, 0.0
        if t >= T:
            return w * (0.5 * T + t - T), w
        s = t / T
        return w * T * s**4 * (2.5 - 3.0 * s + s * s), w * s**3 * (10.0 - 15.0 * s + 6.0 * s * s)

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Reference position [m] and velocity [m/s] at time t [s]."""
        phi, rate = self.phase(t)
        (a, b), r = self.axes, self.radius_m
        x, v = self.center.copy(), np.zeros(self.dim)
        c, s = math.cos(phi), math.sin(phi)
        x[a] += r * c
        x[b] += r * s
        v[a], v[b] = -r * s * rate, r * c * rate
        return x, v
