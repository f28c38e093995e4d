"""Compiled semi-implicit Euler velocity update of both arms, with the works of the step."""

from __future__ import annotations

from teleop.jit.compile import njit
from teleop.jit.small_matrix import matvec, spd_solve


@njit
def _dot(a, b) -> float:
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i] * b[i]
    return s


@njit
def semi_implicit_velocities(
    M1, C1, g1, v1, tau1, tau_h, M2, C2, g2, v2, tau2, tau_e, h, works, w1, w2
) -> None:
    """New velocities v+ = v + h M^-1 (tau + tau_ext - C v - g) of both arms, into w1, w2.

    Adds to ``works`` (W_ctrl, W_human, W_env) [J] the step's works h tau^T (v + v+)/2.
    """
    w1[:] = v1 + h * spd_solve(M1, tau1 + tau_h - matvec(C1, v1) - g1)
    w2[:] = v2 + h * spd_solve(M2, tau2 + tau_e - matvec(C2, v2) - g2)
    mean1, mean2 = 0.5 * (v1 + w1), 0.5 * (v2 + w2)
    works[0] += h * (_dot(tau1, mean1) + _dot(tau2, mean2))
    works[1] += h * _dot(tau_h, mean1)
    works[2] += h * _dot(tau_e, mean2)
