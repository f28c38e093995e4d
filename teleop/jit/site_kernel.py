"""Compiled pieces of the site split: the task force f1 and the master's joint torque.

The slave site's controller gives the master's joint torque tau1 (gravity g1 included); the
master site needs the task force f1 with J1^T f1 = tau1 - g1 (J1 square, docs/delay.md,
section 1), and applies tau1 = J1(q1)^T f1 + g1(q1) with its own current Jacobian.
"""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit, njit_inline
from teleop.jit.port_torque import port_torque

SINGULAR_PIVOT = 1e-300  # a pivot below this makes J1^T singular for the solve


@njit_inline
def _solve(A_in: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The x with A x = b by Gaussian elimination with partial pivoting (A square, small).

    Returns NaNs when a pivot vanishes (A singular).
    """
    n = b.shape[0]
    A = A_in.copy()
    x = b.copy()
    for col in range(n):
        pivot = col
        for row in range(col + 1, n):
            if abs(A[row, col]) > abs(A[pivot, col]):
                pivot = row
        if abs(A[pivot, col]) < SINGULAR_PIVOT:
            return np.full(n, np.nan)
        if pivot != col:
            for j in range(n):
                A[col, j], A[pivot, j] = A[pivot, j], A[col, j]
            x[col], x[pivot] = x[pivot], x[col]
        for row in range(col + 1, n):
            factor = A[row, col] / A[col, col]
            for j in range(col, n):
                A[row, j] -= factor * A[col, j]
            x[row] -= factor * x[col]
    for row in range(n - 1, -1, -1):
        acc = x[row]
        for j in range(row + 1, n):
            acc -= A[row, j] * x[j]
        x[row] = acc / A[row, row]
    return x


@njit
def task_force(J1, tau1, g1, f_held, xdot1, f1_out) -> float:
    """f1 [N] with J1^T f1 = tau1 - g1 [N m] into ``f1_out`` (NaNs when J1 is singular).

    Returns:
        The power f_held . xdot1 [W] of the force held at the slave site's port over the
        last sample and the master velocity the controller used.
    """
    f1_out[:] = _solve(J1.T, tau1 - g1)
    power = 0.0
    for r in range(xdot1.shape[0]):
        power += f_held[r] * xdot1[r]
    return power


@njit
def applied_torque(J1, f1, g1, limit, xdot1, tau1_out) -> tuple[bool, float]:
    """tau1 = J1^T f1 + g1 [N m], clipped to |tau1| <= limit, into ``tau1_out``.

    Returns:
        (some entry was clipped, the port power f1 . xdot1 [W]).
    """
    return port_torque(J1, f1, g1, limit, xdot1, tau1_out)
