"""`SampledWork`: the work of a torque held over each sample, as a site's tank books it.

A zero-order-hold torque tau(k-1) held from q(k-1) to q(k) does exactly the work

    W(k) = tau(k-1)^T (q(k) - q(k-1))   [J]

whatever the motion within the sample (docs/delay.md, section 5), in the arm's joint
coordinates (``Robot.angles``: continuous joints as angles).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from teleop.jit.site_kernel import held_work


class SampledWork:
    """The sampled work of the torque a site holds (see the module).

    Args:
        angles: q -> the joint coordinates (nv,) the work is booked in [rad].
    """

    def __init__(self, angles: Callable[[np.ndarray], np.ndarray]):
        self._angles_of = angles
        self.reset()

    def reset(self) -> None:
        """Forget the last sample: the next :meth:`advance` books nothing."""
        self._angles: np.ndarray | None = None
        self._tau: np.ndarray | None = None

    def advance(self, q: np.ndarray) -> float:
        """The held torque's work from the last call's q to this q [J] (0 at the first)."""
        angles = self._angles_of(q)
        previous, self._angles = self._angles, angles
        if previous is None or self._tau is None:
            return 0.0
        return held_work(self._tau, angles, previous)

    def hold(self, tau: np.ndarray) -> None:
        """The torque held over the coming sample [N m]."""
        self._tau = tau
