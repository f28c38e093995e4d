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
rejected, credited (WINDOW)]`` ([J], then its inbox's newest credited packet, its count of
rejected ones and, in each slot seq mod WINDOW, seq + 1 of the newest packet credited there, 0
for none), its parameters ``[initial, low, band, max, desired, transfer_fraction,
drain_time]`` ([J], [s]): the formulas of :class:`~teleop.passivity.energy_tank.EnergyTank` and
:class:`~teleop.passivity.energy_tank.TankInbox` are written here once, and a link tank's
tick (credit the packet, book the sample, gate the torque) is one call.
"""

from __future__ import annotations

import math

import numpy as np

from teleop.jit.compile import njit, njit_inline
from teleop.jit.joint_step import joint_step
from teleop.jit.port_torque import port_torque
from teleop.jit.small_matrix import cholesky

LEVEL, STORED, DRAWN, SENT, RECEIVED, OVERFLOW, LAST_SEQ, REJECTED, CREDITED = range(9)
WINDOW = 1024  # packets the inbox tells apart: a packet is credited unless it, or a packet a
# multiple of WINDOW sequence numbers newer, was (1.024 s of reordering at 1 kHz)
BOOKS = CREDITED + WINDOW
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
    """Credit packet seq's energy once, whenever it arrives (late, after newer ones, too).

    The slot seq mod WINDOW holds seq + 1 of the newest packet credited in it, and a slot only
    grows: a packet credited before (a duplicate, or the newest packet read again at the next
    tick) finds its own or a newer seq there and is rejected, and so is one so late that a
    packet WINDOW sequence numbers newer took its slot (its energy is lost, which is safe).
    """
    ok = seq >= 0 and seq < 2.0**53 and math.isfinite(energy) and energy >= 0
    slot = CREDITED + (int(seq) % WINDOW if ok else 0)
    if not ok or books[slot] >= seq + 1.0:
        books[REJECTED] += 1
        return False
    books[slot] = seq + 1.0
    books[LAST_SEQ] = max(books[LAST_SEQ], seq)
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
    """Credit a packet's finite energy >= 0 [J] once (see _accept); else count it rejected."""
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
def _book_held(books: np.ndarray, prm: np.ndarray, held: np.ndarray, q: np.ndarray) -> None:
    """Draw the held torque's exact work over the sample that ends at q [rad] from the tank.

    ``held`` = ``[valid, scale, tau (n), offset (n), q_prev (n)]``: the site held scale (tau
    - offset) [N m] since the joint coordinates q_prev [rad] (the offset: what the site adds
    that the tank does not pay for, gravity); the work is scale (tau - offset)^T (q - q_prev)
    [J], none before the first held torque (valid 0), with a continuous joint's step taken the
    short way round (:func:`~teleop.jit.joint_step.joint_step`). q becomes the next sample's
    start.
    """
    n = q.shape[0]
    work = 0.0
    if held[0] != 0.0:
        for i in range(n):
            work += (held[2 + i] - held[2 + n + i]) * joint_step(q[i], held[2 + 2 * n + i], True)
    _add(books, prm, -(held[1] * work))
    for i in range(n):
        held[2 + 2 * n + i] = q[i]


@njit_inline
def _hold(held: np.ndarray, tau: np.ndarray, offset: np.ndarray, scale: float) -> None:
    """The site holds scale (tau - offset) [N m] over the coming sample (see _book_held)."""
    n = tau.shape[0]
    held[0], held[1] = 1.0, scale
    for i in range(n):
        held[2 + i], held[2 + n + i] = tau[i], offset[i]


@njit
def gated_force_torque(books, prm, held, seq, energy, q, M, J, v, xdot, f_rx, local, limit, dt,
                       tau_out, f_out) -> tuple[bool, float]:  # fmt: skip
    """The impedance side's tank tick: credit, book the sample, gate, apply, hold.

    Credits the packet (seq >= 0), draws the held torque's work (:func:`_book_held`), gates
    the received task force f_rx [N] by the largest s of its torque J^T f_rx within the
    budget, f_out = s f_rx, and applies tau_out = J^T f_out + local [N m] clipped to ``limit``
    (:func:`~teleop.jit.port_torque.port_torque`); the tank pays for tau_out - local
    over the coming sample.

    Args:
        books: The tank's books (BOOKS,) [J and counts], updated in place.
        prm: The tank's parameters (see the module) [J], [s].
        held: The held record (see :func:`_book_held`), updated in place.
        seq: The packet's sequence number (-1: none yet).
        energy: The packet's energy [J].
        q: The arm's joint coordinates at this tick (n,) [rad].
        M: Its joint inertia (n, n) [kg m^2].
        J: Its task Jacobian (m, n).
        v: Its joint velocity (n,) [rad/s].
        xdot: Its task velocity (m,) [m/s].
        f_rx: The received task force (m,) [N].
        local: What the site adds to J^T f (n,) [N m] (gravity, a local null-space torque).
        limit: |tau| bound (n,) [N m].
        dt: Sample period [s].
        tau_out: The joint torque (n,) [N m], written in place.
        f_out: The force applied (m,) [N], written in place.

    Returns:
        (some entry was clipped, the port power f_out . xdot [W]).
    """
    if seq >= 0:
        _accept(books, prm, seq, energy)
    _book_held(books, prm, held, q)
    a, b = _force_terms(M, J, v, f_rx, dt)
    s = _largest_scale(a, b, _budget(books, prm, dt))
    for i in range(f_rx.shape[0]):
        f_out[i] = f_rx[i] if s == 1.0 else s * f_rx[i]
    clipped, power = port_torque(J, f_out, local, limit, xdot, tau_out)
    _hold(held, tau_out, local, 1.0)
    return clipped, power


@njit
def gated_torque(books, prm, held, seq, energy, q, M, v, tau, offset, dt, tau_out) -> float:
    """The admittance side's tank tick: credit, book the sample, gate tau - offset [N m].

    Credits and books as :func:`gated_force_torque`; tau_out = s (tau - offset) + offset
    with s the gate of tau - offset (the controller's torque less what the tank does not pay
    for, gravity), held over the coming sample. Returns s in [0, 1].
    """
    if seq >= 0:
        _accept(books, prm, seq, energy)
    _book_held(books, prm, held, q)
    a, b = _terms(M, v, tau - offset, dt)
    s = _largest_scale(a, b, _budget(books, prm, dt))
    for i in range(tau.shape[0]):
        tau_out[i] = tau[i] if s == 1.0 else s * (tau[i] - offset[i]) + offset[i]
    _hold(held, tau, offset, s)
    return s
