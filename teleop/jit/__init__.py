"""Compiled kernels for the 1 kHz loop: numba-jitted small-matrix algebra.

Everything here works on plain float64 arrays of a few rows (a task of at most 6 rows, arms
of at most a few tens of joints), where numpy's per-call overhead (about 1 us) dwarfs the
arithmetic. Functions are compiled on first use and cached on disk next to the module
(numba's ``cache=True``); ``NUMBA_DISABLE_JIT=1`` runs them as plain Python for debugging.

One rule keeps the on-disk cache sound: a function is either an entry point, called from
Python (the ``*_kernel`` modules), or a helper, called only from compiled code
(:mod:`teleop.jit.small_matrix` and names with a leading underscore), never both. Numba
0.68 fails to box the result of a cached function called from Python once a cached caller
has loaded it ("NRT_adapt_ndarray_to_python: descr is NULL"); ``tests/test_jit.py`` runs
every entry point in a fresh process to hold the rule.
"""

from teleop.jit.compile import njit

__all__ = ["njit"]
