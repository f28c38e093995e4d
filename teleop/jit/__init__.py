"""Compiled kernels for the 1 kHz loop: numba-jitted small-matrix algebra.

Everything here works on plain float64 arrays of a few rows (a task of at most 6 rows, arms
of at most a few tens of joints), where numpy's per-call overhead (about 1 us) dwarfs the
arithmetic. Functions are compiled on first use and cached on disk next to the module
(numba's ``cache=True``); ``NUMBA_DISABLE_JIT=1`` runs them as plain Python for debugging.
"""

from teleop.jit.compile import njit

__all__ = ["njit"]
