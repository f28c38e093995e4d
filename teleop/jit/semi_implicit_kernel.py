"""Compiled semi-implicit Euler velocity update of both arms, with the works of the step."""

from __future__ import annotations

from teleop.jit.compile import njit
from teleop.jit.joint_dynamics import acceleration
from teleop.jit.small_matrix import dot


@njit
def semi_implicit_velocities(
    M1, C1, g1, v1, tau1, tau_h, M2, C2, g2, v2, tau2, tau_e, h, works, w1, w2
) -> None:
    """New velocities v+ = v + h M^-1 (tau + tau_ext - C v - g) of both arms, into w1, w2.

    Adds to ``works`` (W_ctrl, W_human, W_env) [J] the step's works h tau^T (v + v+)/2.
    """
    w1[:] = v1 + h * acceleration(M1, C1, g1, v1, tau1 + tau_h)
    w2[:] = v2 + h * acceleration(M2, C2, g2, v2, tau2 + tau_e)
    mean1, mean2 = 0.5 * (v1 + w1), 0.5 * (v2 + w2)
    works[0] += h * (dot(tau1, mean1) + dot(tau2, mean2))
    works[1] += h * dot(tau_h, mean1)
    works[2] += h * dot(tau_e, mean2)
