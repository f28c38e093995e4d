"""What a run's figures draw of its log, read in one pass over its chunks: bounded memory.

A figure some 900 pixels wide shows a few points per pixel column at most. A log of up to
:data:`EXACT_ROWS` rows is drawn row by row; a longer one is reduced, column by column, to
:data:`BUCKETS` buckets of consecutive rows, each drawn through its first, smallest, largest
and last value in time order (the M4 reduction: at the figure's resolution the line is the
one through every row, its spikes included). A path (one position against another) is drawn
through every n-th row, at most :data:`PATH_ROWS` of them, and the last. The log is read by
:meth:`~teleop.simulation.run_log.RunLog.chunks`, so the memory is that of the buckets (about
:data:`BUCKETS` x 4 points per column), whatever the run's length.
"""

from __future__ import annotations

import math

import numpy as np

from teleop.simulation.run_log import LogView, RunLog

EXACT_ROWS = 20_000
BUCKETS = 4_000
PATH_ROWS = 20_000
#: The log's groups a figure may draw as lines over time (those the log holds are read).
LINES = ("x1", "x2", "xE", "tau1", "tau2", "tau_h", "tau_h_hat", "tau_e", "q2", "E_kin")
LINES += ("W_ctrl", "W_human", "W_env", "W_link", "E_pc", "H_master", "H_slave", "f1_k", "f_e")
#: Series a figure draws that are sums of the log's columns [J]: E_pot - E_pot(0), and the
#: balance residual E - E(0) - (W_ctrl + W_human + W_env).
DERIVED = ("E_pot_change", "residual")
PATHS = ("x1", "x2")

Line = tuple[np.ndarray, np.ndarray]  # (times [s], values) of one column


class PlotData:
    """The lines and paths a run's figures draw (see the module docstring).

    Attributes:
        position_dim: k, the task's position coordinates (the log layout's).
        rows: The log's rows.
        potential_varies: Whether E_pot is not the same in every row.
    """

    def __init__(self, log: RunLog):
        """Read ``log`` once, chunk by chunk."""
        layout, rows = log.layout, log.rows
        self.position_dim, self.rows = layout.position_dim, rows
        held = {g.name for g in layout.groups}
        bucket = 1 if rows <= EXACT_ROWS else math.ceil(rows / BUCKETS)
        self._lines = {name: _Reduced(bucket) for name in (*LINES, *DERIVED) if _has(name, held)}
        self._paths: dict[str, list[np.ndarray]] = {name: [] for name in PATHS}
        self._stride = max(1, math.ceil(rows / PATH_ROWS))
        self._e0: tuple[float, float] | None = None
        self.potential_varies = False
        start = 0
        for chunk in log.chunks(bucket * math.ceil(8192 / bucket)):  # whole buckets
            self._add(chunk, start)
            start += chunk.rows

    def has(self, name: str) -> bool:
        """Whether the log holds the series ``name``."""
        return name in self._lines

    def lines(self, name: str) -> list[Line]:
        """The drawn points of each column of the series ``name``, in time order."""
        return self._lines[name].lines()

    def path(self, name: str) -> np.ndarray:
        """The rows of the block ``name`` a path is drawn through, (points, size)."""
        return np.concatenate(self._paths[name])

    def _add(self, chunk: LogView, start: int) -> None:
        t = chunk.column("t")
        for name, reduced in self._lines.items():
            reduced.add(t, self._values(chunk, name))
        picked = (start + np.arange(chunk.rows)) % self._stride == 0
        if start + chunk.rows == self.rows:
            picked[-1] = True  # (the path ends where the run ended)
        for name in PATHS:
            self._paths[name].append(chunk.block(name)[picked])

    def _values(self, chunk: LogView, name: str) -> np.ndarray:
        """The series ``name`` of a chunk, (rows, columns)."""
        if name not in DERIVED:
            return chunk.block(name)
        kinetic, potential = chunk.column("E_kin"), chunk.column("E_pot")
        if self._e0 is None:
            self._e0 = (float(kinetic[0]), float(potential[0]))
        if name == "E_pot_change":
            self.potential_varies |= bool(np.any(potential != self._e0[1]))
            return (potential - self._e0[1])[:, None]
        works = chunk.column("W_ctrl") + chunk.column("W_human") + chunk.column("W_env")
        return (kinetic + potential - sum(self._e0) - works)[:, None]


def _has(name: str, held: set[str]) -> bool:
    needs = {"E_pot_change": ("E_pot",), "residual": ("E_kin", "E_pot", "W_ctrl")}
    return all(n in held for n in needs.get(name, (name,)))


class _Reduced:
    """A series reduced per column to buckets of ``bucket`` rows (M4; 1: every row kept).

    Chunks must hold whole buckets, but for the last one.
    """

    def __init__(self, bucket: int):
        self.bucket = bucket
        self._t: list[np.ndarray] = []
        self._y: list[np.ndarray] = []

    def add(self, t: np.ndarray, y: np.ndarray) -> None:
        """Fold in a chunk: times (n,) [s] and values (n, columns)."""
        b = self.bucket
        whole = len(t) // b * b
        for part in (slice(0, whole), slice(whole, len(t))):
            size = b if part.start == 0 else len(t) - whole
            if part.stop > part.start:
                self._add_buckets(t[part], y[part], size)

    def _add_buckets(self, t: np.ndarray, y: np.ndarray, size: int) -> None:
        """Buckets of ``size`` rows each: their first, min, max and last point per column."""
        if size == 1:
            self._t.append(np.repeat(t[:, None], y.shape[1], axis=1))
            self._y.append(np.array(y))
            return
        m, w = len(t) // size, y.shape[1]
        yb, tb = y.reshape(m, size, w), t.reshape(m, size)
        first, last = np.zeros((m, w), int), np.full((m, w), size - 1)
        order = np.sort(np.stack((first, _arg(yb, True), _arg(yb, False), last), axis=1), axis=1)
        self._y.append(np.take_along_axis(yb, order, axis=1).reshape(4 * m, w))
        self._t.append(tb[np.arange(m)[:, None, None], order].reshape(4 * m, w))

    def lines(self) -> list[Line]:
        """(times, values) of each column."""
        t, y = np.concatenate(self._t), np.concatenate(self._y)
        return [(t[:, k], y[:, k]) for k in range(y.shape[1])]


def _arg(blocks: np.ndarray, smallest: bool) -> np.ndarray:
    """The row of each bucket's smallest (else largest) value per column; NaN rows skipped."""
    if smallest:
        return np.where(np.isnan(blocks), np.inf, blocks).argmin(axis=1)
    return np.where(np.isnan(blocks), -np.inf, blocks).argmax(axis=1)
