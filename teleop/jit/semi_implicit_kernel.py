"""Compiled semi-implicit Euler velocity update of one arm, with the works of the step."""

from __future__ import annotations

from teleop.jit.compile import njit
from teleop.jit.joint_dynamics import acceleration
from teleop.jit.small_matrix import dot


@njit
def semi_implicit_velocity(M, C, g, v, tau, tau_ext, h, w) -> tuple[float, float]:
    """New velocity v+ = v + h M^-1 (tau + tau_ext - C v - g), eq. (1), written into w.

    Returns:
        The step's works (control, external) [J]: h tau^T (v + v+)/2 and
        h tau_ext^T (v + v+)/2, exact for a constant inertia.
    """
    w[:] = v + h * acceleration(M, C, g, v, tau + tau_ext)
    mean = 0.5 * (v + w)
    return h * dot(tau, mean), h * dot(tau_ext, mean)
