"""The link tanks' gate of a held torque over one sample, compiled (docs/delay.md, section 5).

A torque s tau held over dt on a free arm at joint velocity v does the work

    W(s) = s tau^T v dt + s^2 tau^T M^-1 tau dt^2 / 2 + O(dt^3).

The tanks bound it by s a + s^2 b with a = tau^T v dt and b = tau^T M^-1 tau dt^2 >= 0, twice
the free arm's second-order term: for a braking torque (a < 0) the bound is <= 0 only up to
s = -a / b, the torque that just stops the free arm at the end of the sample. Beyond it the
torque reverses the motion within the sample, and any other force that slows the arm (the
hand's damping, a wall) makes that reversal draw: the exact free-arm term allows twice that
torque and was seen to let a tank fall below zero at 100 Hz. b = |L^-1 tau|^2 dt^2 with
M = L L^T (Cholesky and one forward substitution in one loop, no solve).

The gate is the largest s in [0, 1] with s a + s^2 b <= B, B >= 0 the tank's budget
(:meth:`~teleop.passivity.energy_tank.EnergyTank.budget_J`): a torque whose bound is within B
(braking, holding still, any torque a filled tank can pay) is applied whole; otherwise s
solves b s^2 + a s = B. Only the energy-injecting part of the torque is gated.
"""

from __future__ import annotations

import math

import numpy as np

from teleop.jit.compile import njit, njit_inline


@njit
def draw_terms(M: np.ndarray, v: np.ndarray, tau: np.ndarray, dt: float) -> tuple[float, float]:
    """(a, b) [J] of the draw bound s a + s^2 b of the torque s tau held over dt.

    Args:
        M: Joint inertia (n, n) [kg m^2], symmetric positive definite.
        v: Joint velocity (n,) [rad/s].
        tau: Torque (n,) [N m].
        dt: Sample period [s].

    Returns:
        a = tau^T v dt and b = tau^T M^-1 tau dt^2 [J] (NaN if M is not positive definite).
    """
    return _terms(M, v, tau, dt)


@njit
def largest_scale(a: float, b: float, budget: float) -> float:
    """The largest s in [0, 1] with s a + s^2 b <= budget (a, b, budget [J]; 0 if not finite)."""
    return _largest_scale(a, b, budget)


@njit
def torque_gate(M: np.ndarray, v: np.ndarray, tau: np.ndarray, dt: float, budget: float) -> float:
    """The gate s of a joint torque tau [N m] (arguments as :func:`draw_terms`, budget [J])."""
    a, b = _terms(M, v, tau, dt)
    return _largest_scale(a, b, budget)


@njit
def force_gate(
    M: np.ndarray, J: np.ndarray, v: np.ndarray, f: np.ndarray, dt: float, budget: float
) -> float:
    """The gate s of a task force f [N], applied as tau = J^T f (J: task Jacobian (m, n))."""
    m, n = J.shape
    tau = np.zeros(n)
    for i in range(m):
        for j in range(n):
            tau[j] += J[i, j] * f[i]
    a, b = _terms(M, v, tau, dt)
    return _largest_scale(a, b, budget)


@njit_inline
def _terms(M: np.ndarray, v: np.ndarray, tau: np.ndarray, dt: float) -> tuple[float, float]:
    """(a, b) [J] of :func:`draw_terms`: Cholesky of M and forward substitution together."""
    n = M.shape[0]
    L = np.zeros((n, n))
    a, b = 0.0, 0.0
    y = np.empty(n)
    for j in range(n):
        d = M[j, j]
        for r in range(j):
            d -= L[j, r] * L[j, r]
        if not d > 0.0:
            return np.nan, np.nan
        L[j, j] = np.sqrt(d)
        for i in range(j + 1, n):
            s = M[i, j]
            for r in range(j):
                s -= L[i, r] * L[j, r]
            L[i, j] = s / L[j, j]
        s = tau[j]
        for r in range(j):
            s -= L[j, r] * y[r]
        y[j] = s / L[j, j]
        b += y[j] * y[j]
        a += tau[j] * v[j]
    return a * dt, b * dt * dt


@njit_inline
def _largest_scale(a: float, b: float, budget: float) -> float:
    """:func:`largest_scale`: 1 if a + b <= B, else the root of b s^2 + a s = B in [0, 1]."""
    if not (math.isfinite(a) and math.isfinite(b) and math.isfinite(budget)):
        return 0.0
    budget = max(budget, 0.0)
    if a + b <= budget:
        return 1.0
    root = math.sqrt(a * a + 4.0 * b * budget)
    if a > 0.0:  # the root without cancellation
        return 2.0 * budget / (a + root)
    # here b > B - a >= 0, and the root lies in [0, 1): b s^2 + a s - B is <= 0 at 0, > 0 at 1
    return (root - a) / (2.0 * b)
