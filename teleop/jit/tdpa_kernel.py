"""Compiled samples of the two-port TDPA's observers and passivity controllers.

The books of one port are a float64 array ``[E_in, E_out, E_pc, E_in_remote, W_observed,
dissipated]`` [J], updated in place (the last two: the last sample's W before its correction
and the energy the correction dissipated); the formulas are those of
:mod:`teleop.passivity.tdpa` (docs/delay.md, section 4).
"""

from __future__ import annotations

import math

import numpy as np

from teleop.jit.compile import njit, njit_inline
from teleop.jit.port_torque import port_torque
from teleop.jit.small_matrix import matmul_nt, matvec_t, spd_solve

E_IN, E_OUT, E_PC, E_IN_REMOTE, W_OBSERVED, DISSIPATED = 0, 1, 2, 3, 4, 5
BOOKS = 6  # entries of a port's books


@njit_inline
def _observe(books: np.ndarray, power_in: float, E_in_remote: float, dt: float) -> float:
    """Book one sample of the power entering the channel [W]; W after it [J]."""
    books[E_IN_REMOTE] = max(books[E_IN_REMOTE], E_in_remote)
    if power_in >= 0:
        books[E_IN] += power_in * dt
    else:
        books[E_OUT] -= power_in * dt
    return books[E_IN_REMOTE] - books[E_OUT] + books[E_PC]


@njit_inline
def _book(books: np.ndarray, W_observed: float, dissipated: float) -> None:
    books[W_OBSERVED], books[DISSIPATED] = W_observed, dissipated
    books[E_PC] += dissipated


@njit
def observe_sample(books: np.ndarray, power_in: float, E_in_remote: float, dt: float) -> float:
    """:func:`_observe` for Python callers: W after the sample [J]."""
    return _observe(books, power_in, E_in_remote, dt)


@njit
def impedance_sample(books, v, f_rx, E_in_remote, dt, damping_max, damping_force_max,
                     velocity_min, f_out) -> None:  # fmt: skip
    """The force f = f_rx - beta v into ``f_out`` [N].

    Books the sample's W observed and the energy dissipated [J].

    beta = min(-W / (dt |v|^2), damping_max, damping_force_max / |v|) on a deficit W < 0,
    none below ``velocity_min``; the power entering the channel is -f_rx . v.
    """
    _impedance(books, v, f_rx, E_in_remote, dt, damping_max, damping_force_max, velocity_min,
               f_out)  # fmt: skip


@njit
def impedance_torque(books, prm, J, xdot, f_rx, E_in_remote, dt, local, limit, tau_out,
                     f_out) -> tuple[bool, float]:  # fmt: skip
    """The impedance side's port in one call: :func:`impedance_sample`, then the torque.

    The force f_out as :func:`impedance_sample` at the port velocity xdot, then tau_out =
    J^T f_out + local clipped to ``limit`` (:func:`~teleop.jit.port_torque.port_torque`).

    Args:
        books: The port's books (BOOKS,) [J], updated in place.
        prm: ``[damping_max [N s/m], damping_force_max [N], velocity_min [m/s]]``.
        J: The arm's task Jacobian (m, n).
        xdot: The port's task velocity (m,) [m/s].
        f_rx: The received task force (m,) [N].
        E_in_remote: The newest E_in the other side sent [J].
        dt: Sample period [s].
        local: What the site adds to J^T f (n,) [N m].
        limit: |tau| bound (n,) [N m].
        tau_out: The joint torque (n,) [N m], written in place.
        f_out: The force applied (m,) [N], written in place.

    Returns:
        (some entry was clipped, the port power f_out . xdot [W]).
    """
    _impedance(books, xdot, f_rx, E_in_remote, dt, prm[0], prm[1], prm[2], f_out)
    return port_torque(J, f_out, local, limit, xdot, tau_out)


@njit_inline
def _impedance(books, v, f_rx, E_in_remote, dt, damping_max, damping_force_max, velocity_min,
               f_out) -> None:  # fmt: skip
    """:func:`impedance_sample` for compiled callers (the force into ``f_out``, the books)."""
    m = v.shape[0]
    p, v2 = 0.0, 0.0
    for i in range(m):
        p -= f_rx[i] * v[i]
        v2 += v[i] * v[i]
    W = _observe(books, p, E_in_remote, dt)
    beta = 0.0
    if W < 0 and v2 > velocity_min * velocity_min:
        beta = min(-W / (dt * v2), damping_max, damping_force_max / math.sqrt(v2))
    for i in range(m):
        f_out[i] = f_rx[i] - beta * v[i]
    _book(books, W, beta * v2 * dt)


@njit
def admittance_sample(books, drift, v_rx, f, E_in_remote, dt, drift_rate, force_min,
                      correction_max, v_out) -> None:  # fmt: skip
    """The velocity v = v_rx - drift_rate d + alpha f into ``v_out`` [m/s].

    Books the sample's W observed and the energy dissipated [J].

    alpha = min(-W / (dt |f|^2), correction_max / |f|) on a deficit, none below
    ``force_min``; the power entering the channel is f . v; the drift d integrates
    v - v_rx (in place).
    """
    _admittance(books, drift, v_rx, f, E_in_remote, dt, drift_rate, force_min, correction_max,
                v_out)  # fmt: skip


@njit
def received_motion(books, drift, prm, J, v, x, xdot_rx, f, E_in_remote, dt, v_out, x_out,
                    xdot_out) -> None:  # fmt: skip
    """The admittance side's sample, and the received arm state moved with it.

    The task velocity xdot_out as :func:`admittance_sample` (``prm`` = ``[drift_rate,
    force_min, correction_max]``), the joint velocity v_out = v + J^T (J J^T)^-1 (xdot_out -
    xdot_rx) [rad/s] (the smallest change that gives it; J^-1 for a square J; none when
    xdot_out = xdot_rx or J is exactly singular) and the position x_out = x + drift[:len(x)]
    [m], all into the ``*_out`` arrays.
    """
    _admittance(books, drift, xdot_rx, f, E_in_remote, dt, prm[0], prm[1], prm[2], xdot_out)
    dx = xdot_out - xdot_rx
    v_out[:] = v
    if np.any(dx != 0.0):
        dv = matvec_t(J, spd_solve(matmul_nt(J, J), dx))
        if np.all(np.isfinite(dv)):  # J exactly singular: the task velocity alone moves
            for i in range(v.shape[0]):
                v_out[i] += dv[i]
    for i in range(x.shape[0]):
        x_out[i] = x[i] + drift[i]


@njit_inline
def _admittance(books, drift, v_rx, f, E_in_remote, dt, drift_rate, force_min, correction_max,
                v_out) -> None:  # fmt: skip
    m = v_rx.shape[0]
    p, f2 = 0.0, 0.0
    for i in range(m):
        v_out[i] = v_rx[i] - drift_rate * drift[i]
        p += f[i] * v_out[i]
        f2 += f[i] * f[i]
    W = _observe(books, p, E_in_remote, dt)
    alpha = 0.0
    if W < 0 and f2 > force_min * force_min:
        alpha = min(-W / (dt * f2), correction_max / math.sqrt(f2))
    for i in range(m):
        v_out[i] += alpha * f[i]
        drift[i] += (v_out[i] - v_rx[i]) * dt
    _book(books, W, alpha * f2 * dt)
