"""The human-torque observer on the master, eqs. (47)-(50)."""

from __future__ import annotations

import numpy as np

from teleop.jit.observer_kernel import observer_acceleration, observer_update
from teleop.robot.robot_state import RobotState


class HumanTorqueObserver:
    """Estimates the human's joint torque from the master's measured velocity.

    The acceleration model (48), ``thetahat_ddot = M1^-1 (tau1 - C1 v - g1) + tauF_hat``,
    is integrated at the control rate; with ``e_f = v - thetahat_dot`` (49),

        tauF_hat = (Kf + I)(e_f + int e_f) + Kl int tanh(e_f)            (50)

    estimates M1^-1 tau_f1, so the human joint torque is ``M1 tauF_hat`` [N m].

    Args:
        kf: Diagonal of Kf (n1,).
        kl: Diagonal of Kl (n1,).
    """

    def __init__(self, kf: np.ndarray, kl: np.ndarray):
        self.kf = np.ascontiguousarray(kf, dtype=float)
        self.kl = np.ascontiguousarray(kl, dtype=float)
        self._vhat: np.ndarray | None = None

    def reset(self, v0: np.ndarray) -> None:
        """Start from the measured velocity v0 [rad/s] with empty integrals."""
        self._vhat = np.array(v0, dtype=float)
        self._int_e = np.zeros_like(self._vhat)
        self._int_tanh = np.zeros_like(self._vhat)
        self._accel = np.zeros_like(self._vhat)
        self._tauF = np.zeros_like(self._vhat)
        self._kf = np.broadcast_to(self.kf, self._vhat.shape).copy()
        self._kl = np.broadcast_to(self.kl, self._vhat.shape).copy()

    def update(self, state: RobotState, dt: float) -> np.ndarray:
        """Advance one control period dt [s] to ``state``; return tau_h estimate [N m].

        Call :meth:`commit` with the torque applied from this tick before the next one.
        """
        if self._vhat is None:
            self.reset(state.v)
        self._state = state
        tau_h = np.empty(len(self._vhat))
        observer_update(
            self._vhat, self._accel, self._int_e, self._int_tanh, self._tauF,
            state.v, state.M, self._kf, self._kl, dt, tau_h,
        )  # fmt: skip
        return tau_h

    def commit(self, tau1: np.ndarray) -> None:
        """Record the master torque tau1 [N m] held until the next tick, for eq. (48)."""
        s = self._state
        observer_acceleration(s.M, s.C, s.g, s.v, tau1, self._tauF, self._accel)
