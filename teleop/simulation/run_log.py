"""The per-tick log of a run: named columns, SI units, one row per control tick."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def log_columns(n1: int, n2: int, m: int, k: int | None = None) -> list[str]:
    """Column names of ``log.csv`` for a pair with n1, n2 joints and task dimension m.

    ``x1_*``, ``x2_*`` are each arm's own task coordinates (for a pose: position, then the
    rotation vector log R); ``xE_*`` is the coordination error in the mapped coordinates;
    ``f_e_*`` has one entry per position coordinate (k, default m); ``clutch``,
    ``saturated`` and ``damped`` are 0/1 flags of the tick.
    """
    k = m if k is None else k

    def vec(name: str, n: int) -> list[str]:
        return [f"{name}_{i}" for i in range(n)]

    return (
        ["t"]
        + vec("q1", n1)
        + vec("dq1", n1)
        + vec("q2", n2)
        + vec("dq2", n2)
        + vec("x1", m)
        + vec("x2", m)
        + vec("tau1", n1)
        + vec("tau2", n2)
        + vec("tau_h", n1)
        + vec("tau_h_hat", n1)
        + vec("tau_e", n2)
        + vec("f_e", k)
        + vec("xE", m)
        + ["clutch", "saturated", "damped"]
        + ["E_kin", "E_pot", "W_ctrl", "W_human", "W_env"]
    )


class RunLog:
    """A preallocated table of the run, filled one control tick at a time.

    Attributes:
        columns: Column names (see :func:`log_columns`).
        data: The rows written so far, (rows, columns).
    """

    def __init__(self, columns: list[str], capacity: int):
        self.columns = columns
        self._index = {c: k for k, c in enumerate(columns)}
        self._table = np.full((capacity, len(columns)), np.nan)
        self.rows = 0

    def append(self, *parts: np.ndarray) -> None:
        """Write one row from 1-D arrays, in column order (wrap scalars: ``np.array([t])``)."""
        np.concatenate(parts, out=self._table[self.rows])
        self.rows += 1

    @property
    def data(self) -> np.ndarray:
        """The filled rows."""
        return self._table[: self.rows]

    def column(self, name: str) -> np.ndarray:
        """One column by name."""
        return self.data[:, self._index[name]]

    def indices(self, prefix: str) -> list[int]:
        """Column indices of ``prefix_0, prefix_1, ...``."""
        return [
            k
            for c, k in self._index.items()
            if c.rsplit("_", 1)[0] == prefix and c.rsplit("_", 1)[-1].isdigit()
        ]

    def block(self, prefix: str) -> np.ndarray:
        """All columns ``prefix_0, prefix_1, ...`` as a (rows, k) array."""
        return self.data[:, self.indices(prefix)]

    def write_csv(self, path: str | Path) -> None:
        """Write ``log.csv`` with a header row."""
        np.savetxt(
            path, self.data, delimiter=",", header=",".join(self.columns), comments="", fmt="%.10g"
        )

    @classmethod
    def read_csv(cls, path: str | Path) -> RunLog:
        """Read a ``log.csv`` written by :meth:`write_csv`."""
        with open(path) as f:
            columns = f.readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        log = cls(columns, len(data))
        log._table[:] = data
        log.rows = len(data)
        return log
