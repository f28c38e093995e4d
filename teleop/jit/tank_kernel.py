"""The link tanks' gate of a held torque over one sample, compiled (docs/delay.md, section 5).

A torque s tau held over dt on a free arm at joint velocity v does the work

    W(s) = s tau^T v dt + s^2 tau^T M^-1 tau dt^2 / 2 + O(dt^3).

The tanks bound it by s a + s^2 b with a = tau^T v dt and b = tau^T M^-1 tau dt^2 >= 0, twice
the free arm's second-order term: for a braking torque (a < 0) the bound is <= 0 only up to
s = -a / b, the torque that just stops the free arm at the end of the sample. Beyond it the
torque reverses the motion within the sample, and any other force that slows the arm (the
hand's damping, a wall) makes that reversal draw: the exact free-arm term allows twice that
torque and was seen to let a tank fall below zero at 100 Hz. b = |L^-1 tau|^2 dt^2 with
M = L L^T (the Cholesky factor of small_matrix and one forward substitution, no solve).

The gate is the largest s in [0, 1] with s a + s^2 b <= B, B >= 0 the tank's budget
(:meth:`~teleop.passivity.energy_tank.EnergyTank.budget_J`): a torque whose bound is within B
(braking, holding still, any torque a filled tank can pay) is applied whole; otherwise s
solves b s^2 + a s = B. Only the energy-injecting part of the torque is gated.

A tank's books are a float64 array ``[H, stored, drawn, sent, received, overflow, last_seq,
rejected]`` ([J], then its inbox's last credited packet and its count of rejected ones), its
parameters ``[initial, low, band, max, desired, transfer_fraction, drain_time]`` ([J], [s]):
the formulas of :class:`~teleop.passivity.energy_tank.EnergyTank` and
:class:`~teleop.passivity.energy_tank.TankInbox` are written here once, and a link tank's
tick (credit the packet, book the sample, gate the torque) is one call.
"""

from __future__ import annotations

import math

import numpy as np

from teleop.jit.compile import njit, njit_inline
from teleop.jit.small_matrix import cholesky

LEVEL, STORED, DRAWN, SENT, RECEIVED, OVERFLOW, LAST_SEQ, REJECTED = range(8)
BOOKS = 8
INITIAL, LOW, BAND, MAX, DESIRED, FRACTION, DRAIN = range(7)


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
    a, b = _force_terms(M, J, v, f, dt)
    return _largest_scale(a, b, budget)


@njit_inline
def _force_terms(M, J, v, f, dt) -> tuple[float, float]:
    """(a, b) of :func:`draw_terms` for tau = J^T f."""
    m, n = J.shape
    tau = np.zeros(n)
    for i in range(m):
        for j in range(n):
            tau[j] += J[i, j] * f[i]
    return _terms(M, v, tau, dt)


@njit_inline
def _terms(M: np.ndarray, v: np.ndarray, tau: np.ndarray, dt: float) -> tuple[float, float]:
    """(a, b) [J] of :func:`draw_terms`: b = |L^-1 tau|^2 dt^2 with M = L L^T."""
    n = M.shape[0]
    L = cholesky(M)
    if not L[0, 0] > 0.0:  # NaN-filled: M is not positive definite
        return np.nan, np.nan
    a, b = 0.0, 0.0
    y = np.empty(n)
    for j in range(n):  # forward substitution L y = tau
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


@njit_inline
def _spill(books: np.ndarray, prm: np.ndarray) -> None:
    if books[LEVEL] > prm[MAX]:
        books[OVERFLOW] += books[LEVEL] - prm[MAX]
        books[LEVEL] = prm[MAX]


@njit_inline
def _add(books: np.ndarray, prm: np.ndarray, energy: float) -> None:
    if energy >= 0:
        books[STORED] += energy
    else:
        books[DRAWN] -= energy
    books[LEVEL] += energy
    _spill(books, prm)


@njit_inline
def _accept(books: np.ndarray, prm: np.ndarray, seq: float, energy: float) -> bool:
    if seq <= books[LAST_SEQ] or not (math.isfinite(energy) and energy >= 0):
        books[REJECTED] += 1
        return False
    books[LAST_SEQ] = seq
    books[LEVEL] += energy
    books[RECEIVED] += energy
    _spill(books, prm)
    return True


@njit_inline
def _budget(books: np.ndarray, prm: np.ndarray, dt: float) -> float:
    room = books[LEVEL] - prm[LOW]
    if room <= 0:
        return 0.0
    u = min(room / prm[BAND], 1.0) if prm[BAND] > 0 else 1.0
    return u * u * (3.0 - 2.0 * u) * room * min(1.0, dt / prm[DRAIN])


@njit
def add_energy(books: np.ndarray, prm: np.ndarray, energy: float) -> None:
    """Store energy (> 0) or draw it (< 0) [J]; the excess over H_max is dissipated."""
    _add(books, prm, energy)


@njit
def accept_packet(books: np.ndarray, prm: np.ndarray, seq: float, energy: float) -> bool:
    """Credit a newer packet's finite energy >= 0 [J] once; else count it rejected."""
    return _accept(books, prm, seq, energy)


@njit
def withdraw_transfer(books: np.ndarray, prm: np.ndarray) -> float:
    """Take fraction * max(0, H - desired) [J] for one outgoing packet."""
    energy = prm[FRACTION] * max(0.0, books[LEVEL] - prm[DESIRED])
    books[LEVEL] -= energy
    books[SENT] += energy
    return energy


@njit
def budget(books: np.ndarray, prm: np.ndarray, dt: float) -> float:
    """B = sigma(u) (H - H_low) min(1, dt / T_drain) [J]."""
    return _budget(books, prm, dt)


@njit_inline
def _held_work(tau_prev, offset_prev, scale_prev, q, q_prev) -> float:
    """tau(k-1)^T (q(k) - q(k-1)) [J]: the held torque's exact work over the sample.

    The held torque is scale_prev (tau_prev - offset_prev) [N m] (the offset: what the site
    adds that the tank does not pay for, gravity).
    """
    work = 0.0
    for i in range(tau_prev.shape[0]):
        work += (tau_prev[i] - offset_prev[i]) * (q[i] - q_prev[i])
    return scale_prev * work


@njit
def gated_force(books, prm, seq, energy, held, q, q_prev, M, J, v, f, dt) -> float:
    """The master tank's tick: credit the packet (seq >= 0), book the sample, gate J^T f.

    The sample's work is that of the torque held since q_prev (``held`` = (tau, offset,
    scale): scale (tau - offset) [N m]; joint coordinates [rad]). Returns the gate s in
    [0, 1] of the task force f [N].
    """
    if seq >= 0:
        _accept(books, prm, seq, energy)
    _add(books, prm, -_held_work(held[0], held[1], held[2], q, q_prev))
    a, b = _force_terms(M, J, v, f, dt)
    return _largest_scale(a, b, _budget(books, prm, dt))


@njit
def gated_torque(books, prm, seq, energy, held, q, q_prev, M, v, tau, offset, dt) -> float:
    """The slave tank's tick: credit the packet, book the sample, gate tau - offset [N m].

    The sample's work as in :func:`gated_force`; the gated torque is the controller's tau
    less what the tank does not pay for (``offset``: gravity).
    """
    if seq >= 0:
        _accept(books, prm, seq, energy)
    _add(books, prm, -_held_work(held[0], held[1], held[2], q, q_prev))
    a, b = _terms(M, v, tau - offset, dt)
    return _largest_scale(a, b, _budget(books, prm, dt))
