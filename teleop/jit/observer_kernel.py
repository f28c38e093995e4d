"""Compiled steps of the human-torque observer, eqs. (47)-(50), updating its state in place."""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.joint_dynamics import acceleration
from teleop.jit.small_matrix import matvec


@njit
def observer_update(vhat, accel, int_e, int_tanh, tauF, v, M, kf, kl, dt, tau_h) -> None:
    """Advance the observer one period dt [s] to the measured velocity v; tau_h = M tauF.

    vhat += dt accel; e = v - vhat (49); the integrals of e and tanh(e) advance by dt e;
    tauF = (Kf + I)(e + int e) + Kl int tanh(e) (50), written into ``tauF``.
    """
    for i in range(v.shape[0]):
        vhat[i] += dt * accel[i]
        e = v[i] - vhat[i]
        int_e[i] += dt * e
        int_tanh[i] += dt * np.tanh(e)
        tauF[i] = (kf[i] + 1.0) * (e + int_e[i]) + kl[i] * int_tanh[i]
    tau_h[:] = matvec(M, tauF)


@njit
def observer_acceleration(M, C, g, v, tau1, tauF, accel) -> None:
    """The model's acceleration (48), M^-1 (tau1 - C v - g) + tauF [rad/s^2], into accel."""
    accel[:] = acceleration(M, C, g, v, tau1) + tauF
