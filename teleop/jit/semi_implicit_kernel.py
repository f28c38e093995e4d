"""Compiled semi-implicit Euler velocity update of one arm, with the works of the step."""

from __future__ import annotations

from teleop.jit.compile import njit, njit_inline
from teleop.jit.joint_dynamics import acceleration
from teleop.jit.small_matrix import dot


@njit_inline
def _step_works(v, w, tau, tau_ext, h) -> tuple[float, float]:
    """The works h tau^T (v + v+)/2, h tau_ext^T (v + v+)/2 [J]; v, v+ = w [rad/s]."""
    mean = 0.5 * (v + w)
    return h * dot(tau, mean), h * dot(tau_ext, mean)


@njit
def semi_implicit_velocity(M, C, g, v, tau, tau_ext, h, w) -> tuple[float, float]:
    """New velocity v+ = v + h M^-1 (tau + tau_ext - C v - g), eq. (1), written into w.

    Returns:
        The step's works (control, external) [J]: h tau^T (v + v+)/2 and
        h tau_ext^T (v + v+)/2, exact for a constant inertia.
    """
    w[:] = v + h * acceleration(M, C, g, v, tau + tau_ext)
    return _step_works(v, w, tau, tau_ext, h)


@njit
def semi_implicit_works(v, w, tau, tau_ext, h) -> tuple[float, float]:
    """The works of a semi-implicit step from v to v+ = w [rad/s] taken elsewhere (MuJoCo's).

    Args:
        v: Velocity at the start of the step (nv,) [rad/s].
        w: Velocity at its end (nv,) [rad/s].
        tau: Control torque held over the step (nv,) [N m].
        tau_ext: External torque held over the step (nv,) [N m].
        h: Step [s].

    Returns:
        (control, external) [J]: h tau^T (v + v+)/2 and h tau_ext^T (v + v+)/2, the same
        works as :func:`semi_implicit_velocity`'s.
    """
    return _step_works(v, w, tau, tau_ext, h)
