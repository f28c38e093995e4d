"""Compiled checks of a received packet's flat payload (:mod:`teleop.link.packet_checks`).

One call per packet: numpy's per-call overhead over the dozen small checks of a state packet
cost about 100 us a packet, these about 1 us. Each returns OK, NON_FINITE or OUT_OF_RANGE.
"""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit
from teleop.jit.small_matrix import cholesky

OK, NON_FINITE, OUT_OF_RANGE = 0, 1, 2
#: The state payload's fields, in the layout's order (``starts`` holds where each begins).
Q, V, G, X, XDOT, M, C, J, JDOT, R, PE, TAU_H, CLUTCH, ENERGY = range(14)
#: The entries of ``bounds``.
X_MAX, J_MAX, M_MAX, C_PER_V, G_MAX, E_MAX, KINETIC_MAX, STAMP_MAX, TOL = range(9)


@njit
def state_fault(p, starts, nv, m, q_lo, q_hi, v_max, tau_max, bounds, stamp) -> int:
    """Why a state payload is refused, or OK (the checks of ``StateChecks``).

    Args:
        p: The payload (n,).
        starts: Where each field begins, then the payload's end (15,).
        nv: The master's number of joints.
        m: Its task dimension.
        q_lo: Lower position bounds (nq,) [rad or m].
        q_hi: Upper position bounds (nq,) [rad or m].
        v_max: |v| bounds (nv,) [rad/s].
        tau_max: |tau_h| bounds (nv,) [N m].
        bounds: The scalar bounds, indexed X_MAX .. TOL.
        stamp: The sender's stamp [s].
    """
    for i in range(p.shape[0]):
        if not np.isfinite(p[i]):
            return NON_FINITE
    q, v = p[starts[Q] : starts[V]], p[starts[V] : starts[G]]
    tau_h = p[starts[TAU_H] : starts[CLUTCH]]
    if stamp > bounds[STAMP_MAX] or not _joints_in(q, v, tau_h, q_lo, q_hi, v_max, tau_max):
        return OUT_OF_RANGE
    Mm = p[starts[M] : starts[C]].reshape((nv, nv))
    speed = _sum_abs(v)
    if not _inertia_in(Mm, v, bounds):
        return OUT_OF_RANGE
    Jm = p[starts[J] : starts[JDOT]].reshape((m, nv))
    if not _kinematics_in(p, starts, Jm, v, speed, bounds):
        return OUT_OF_RANGE
    if _max_abs(p[starts[C] : starts[J]]) > bounds[C_PER_V] * speed + 1e-9:
        return OUT_OF_RANGE
    if _max_abs(p[starts[G] : starts[X]]) > bounds[G_MAX] or abs(p[starts[PE]]) > bounds[G_MAX]:
        return OUT_OF_RANGE
    clutch, energy = p[starts[CLUTCH]], p[starts[ENERGY]]
    if not (clutch == 0.0 or clutch == 1.0) or not 0.0 <= energy <= bounds[E_MAX]:
        return OUT_OF_RANGE
    return OK


@njit
def force_fault(p, f_max, energy_max, stamp_max, stamp) -> int:
    """Why a force payload (f1, then the passivity value) is refused, or OK."""
    for i in range(p.shape[0]):
        if not np.isfinite(p[i]):
            return NON_FINITE
    n = p.shape[0] - 1
    if stamp > stamp_max or _max_abs(p[:n]) > f_max or not 0.0 <= p[n] <= energy_max:
        return OUT_OF_RANGE
    return OK


@njit
def _max_abs(a) -> float:
    out = 0.0
    for i in range(a.shape[0]):
        out = max(out, abs(a[i]))
    return out


@njit
def _sum_abs(a) -> float:
    out = 0.0
    for i in range(a.shape[0]):
        out += abs(a[i])
    return out


@njit
def _joints_in(q, v, tau_h, q_lo, q_hi, v_max, tau_max) -> bool:
    for i in range(q.shape[0]):
        if q[i] < q_lo[i] or q[i] > q_hi[i]:
            return False
    for i in range(v.shape[0]):
        if abs(v[i]) > v_max[i] or abs(tau_h[i]) > tau_max[i]:
            return False
    return True


@njit
def _inertia_in(Mm, v, bounds) -> bool:
    """M within its bound, symmetric, positive definite; 1/2 v^T M v within the limit."""
    n = Mm.shape[0]
    scale, skew, kinetic = 0.0, 0.0, 0.0
    for i in range(n):
        for j in range(n):
            scale = max(scale, abs(Mm[i, j]))
            skew = max(skew, abs(Mm[i, j] - Mm[j, i]))
            kinetic += 0.5 * v[i] * Mm[i, j] * v[j]
    if scale > bounds[M_MAX] or skew > bounds[TOL] * scale or kinetic > bounds[KINETIC_MAX]:
        return False
    return np.isfinite(cholesky(Mm)[n - 1, n - 1]) if n > 0 else True


@njit
def _kinematics_in(p, starts, Jm, v, speed, bounds) -> bool:
    """Whether x is within the reach, J and Jdot within bounds, xdot = J v, R a rotation."""
    m, nv = Jm.shape
    J_max = bounds[J_MAX]
    if _max_abs(p[starts[X] : starts[XDOT]]) > bounds[X_MAX] or _max_abs(Jm.ravel()) > J_max:
        return False
    if _max_abs(p[starts[JDOT] : starts[R]]) > J_max * speed + 1e-9:
        return False
    xdot = p[starts[XDOT] : starts[M]]
    v_top = 0.0
    for j in range(nv):
        v_top = max(v_top, abs(v[j]))
    for i in range(m):
        s = 0.0
        for j in range(nv):
            s += Jm[i, j] * v[j]
        if abs(xdot[i] - s) > bounds[TOL] * (1.0 + J_max * v_top):
            return False
    if starts[PE] == starts[R]:
        return True
    return _rotation(p[starts[R] : starts[PE]].reshape((3, 3)), bounds[TOL])


@njit
def _rotation(Rm, tol) -> bool:
    """R R^T = I to tol, det R > 0."""
    for i in range(3):
        for j in range(3):
            s = Rm[i, 0] * Rm[j, 0] + Rm[i, 1] * Rm[j, 1] + Rm[i, 2] * Rm[j, 2]
            if abs(s - (1.0 if i == j else 0.0)) > tol:
                return False
    det = (
        Rm[0, 0] * (Rm[1, 1] * Rm[2, 2] - Rm[1, 2] * Rm[2, 1])
        - Rm[0, 1] * (Rm[1, 0] * Rm[2, 2] - Rm[1, 2] * Rm[2, 0])
        + Rm[0, 2] * (Rm[1, 0] * Rm[2, 1] - Rm[1, 1] * Rm[2, 0])
    )
    return det > 0.0
