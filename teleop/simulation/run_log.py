"""The per-tick log of a run, streamed to disk as it grows: memory stays flat on long runs.

Rows (float64, SI units, one per control tick, columns as in :mod:`log_layout`) are kept
in a buffer of :attr:`RunLog.CHUNK_ROWS` rows and appended to a binary file whenever it
fills, so a run of any length holds one chunk in memory. The file is ``rows.f64`` in a
folder the caller names, or else an anonymous temporary file that the system removes with
the process, however it ends. Readers go through
:meth:`RunLog.chunks` (bounded memory) or :attr:`RunLog.data` (a read-only ``np.memmap``
of every row). :meth:`RunLog.write` writes a run folder's ``log.csv`` and ``layout.json``
chunk by chunk; :meth:`RunLog.read` reads them back.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from itertools import islice
from pathlib import Path

import numpy as np

from teleop.errors import TeleopError
from teleop.simulation.log_layout import LAYOUT_FILE, LogLayout

LOG_FILE = "log.csv"


class LogView:
    """Rows of a log with access by group name.

    Attributes:
        layout: The log's layout.
        data: The rows, (rows, columns).
    """

    def __init__(self, layout: LogLayout, data: np.ndarray):
        self.layout, self.data = layout, data

    @property
    def rows(self) -> int:
        """Number of rows."""
        return self.data.shape[0]

    def column(self, name: str) -> np.ndarray:
        """A scalar group (``t``, ``E_kin``, ...) as a (rows,) array."""
        return self.data[:, self.layout.slice(name).start]

    def block(self, name: str) -> np.ndarray:
        """A vector group (``q1``, ``f_e``, ...) as a (rows, size) array."""
        return self.data[:, self.layout.slice(name)]


class RunLog:
    """One row per control tick, appended in order and streamed to a binary file.

    Args:
        layout: The columns.
        folder: Where ``rows.f64`` goes (None: an anonymous temporary file).

    Attributes:
        path: The file ``rows.f64``, or None for an anonymous one.
        rows: Number of rows appended.
    """

    CHUNK_ROWS = 1024
    """Rows buffered in memory before they are appended to the file."""

    def __init__(self, layout: LogLayout, folder: str | Path | None = None):
        self.layout = layout
        if folder is None:
            self.path, self._file = None, tempfile.TemporaryFile(prefix="teleop-log-")
        else:
            self.path = Path(folder) / "rows.f64"
            self._file = open(self.path, "w+b")  # open as long as the log lives
        self._buffer = np.empty((self.CHUNK_ROWS, layout.width))
        self._buffered = 0
        self.rows = 0

    @property
    def columns(self) -> list[str]:
        """The column names, in order."""
        return self.layout.columns

    def append(self, *parts: np.ndarray) -> None:
        """Append one row from 1-D arrays, in column order (wrap scalars: ``np.array([t])``)."""
        np.concatenate(parts, out=self._buffer[self._buffered])
        self._buffered += 1
        self.rows += 1
        if self._buffered == self.CHUNK_ROWS:
            self.flush()

    def _append_block(self, block: np.ndarray) -> None:
        self.flush()
        self._write(np.ascontiguousarray(block, dtype=float))
        self.rows += len(block)

    def _write(self, block: np.ndarray) -> None:
        self._file.seek(0, os.SEEK_END)
        self._file.write(block.tobytes())
        self._file.flush()

    def flush(self) -> None:
        """Append the buffered rows to the file."""
        if self._buffered:
            self._write(self._buffer[: self._buffered])
            self._buffered = 0

    def last_row(self) -> np.ndarray:
        """The newest row (from memory when it is still buffered)."""
        if self._buffered:
            return self._buffer[self._buffered - 1].copy()
        return self.data[-1].copy()

    def chunks(self, rows: int = 8192) -> Iterator[LogView]:
        """The rows in order, ``rows`` at a time, read from the file (bounded memory)."""
        self.flush()
        width, fd = self.layout.width, self._file.fileno()
        for start in range(0, self.rows, rows):
            count = min(rows, self.rows - start)
            raw = os.pread(fd, 8 * count * width, 8 * start * width)
            yield LogView(self.layout, np.frombuffer(raw, np.float64).reshape(count, width))

    @property
    def data(self) -> np.ndarray:
        """Every row, (rows, columns): a read-only memory map of the file."""
        self.flush()
        if self.rows == 0:
            return np.empty((0, self.layout.width))
        return np.memmap(self._file, np.float64, "r", shape=(self.rows, self.layout.width))

    def view(self) -> LogView:
        """Every row with access by group name (see :attr:`data`)."""
        return LogView(self.layout, self.data)

    def column(self, name: str) -> np.ndarray:
        """A scalar group over every row (see :meth:`LogView.column`)."""
        return self.view().column(name)

    def block(self, name: str) -> np.ndarray:
        """A vector group over every row (see :meth:`LogView.block`)."""
        return self.view().block(name)

    def indices(self, name: str) -> list[int]:
        """Column indices of group ``name``."""
        return list(range(self.layout.width))[self.layout.slice(name)]

    def write(self, folder: str | Path) -> Path:
        """Write ``log.csv`` and ``layout.json`` into an existing ``folder``; return the CSV.

        ``log.csv``: a header row of column names, then one row per tick, ``%.10g``.
        """
        path = Path(folder) / LOG_FILE
        self.write_csv(path)
        return path

    def write_csv(self, path: str | Path) -> None:
        """Write ``path`` as :meth:`write` does ``log.csv`` (its ``layout.json`` beside it)."""
        path = Path(path)
        with open(path, "w") as f:
            f.write(",".join(self.columns) + "\n")
            for chunk in self.chunks():
                np.savetxt(f, chunk.data, delimiter=",", fmt="%.10g")
        (path.parent / LAYOUT_FILE).write_text(self.layout.to_json())

    @classmethod
    def read(cls, folder: str | Path) -> RunLog:
        """The log of a run folder (``log.csv`` and ``layout.json``), read chunk by chunk."""
        return cls.read_csv(Path(folder) / LOG_FILE)

    @classmethod
    def read_csv(cls, path: str | Path) -> RunLog:
        """A ``log.csv`` with its ``layout.json`` beside it; one-line TeleopError if damaged."""
        path = Path(path)
        if not path.is_file():
            raise TeleopError(
                f"{str(path)!r} does not exist: give a folder written by 'teleop run'"
            )
        layout = LogLayout.read(path.parent)
        log = cls(layout)
        with open(path) as f:
            header = f.readline().strip().split(",")
            if header != layout.columns:
                raise TeleopError(
                    f"{str(path)!r}: the header does not match {LAYOUT_FILE} "
                    f"({len(header)} columns, the layout has {layout.width})"
                )
            line = 2
            while lines := list(islice(f, cls.CHUNK_ROWS)):
                log._append_block(_parse(lines, layout.width, path, line))
                line += len(lines)
        if log.rows == 0:
            raise TeleopError(f"{str(path)!r} holds no rows (header only): the run is damaged")
        return log


def check_rows(log: RunLog, path: Path, clocks: tuple[str, ...], states: tuple[str, ...]) -> None:
    """The rows of a log read back: each clock finite and increasing, each state finite.

    A run's rows follow its ticks and hold the arms' states before the next step, which a
    run that diverged also keeps finite: a row that breaks this was damaged (or moved) after
    the run wrote it. Read chunk by chunk.

    Args:
        log: The log (read from ``path``).
        path: Its ``log.csv`` (for the message; its line 2 is row 0).
        clocks: Scalar groups that must be finite and increase strictly (``t``, ``t_wall``).
        states: Groups that must be finite in every row (``q1``, ``x2``, ...).

    Raises:
        TeleopError: one line naming the file, the line and the column group.
    """
    last, line = dict.fromkeys(clocks, -np.inf), 2
    for chunk in log.chunks():
        for name in clocks:
            values = chunk.column(name)
            steps = np.diff(np.concatenate(([last[name]], values)))
            bad = np.flatnonzero(~(np.isfinite(values) & (steps > 0)))
            if len(bad):
                i = int(bad[0])
                before = last[name] if i == 0 else values[i - 1]
                _damaged(path, line + i, f"{name} = {values[i]:.10g} after {before:.10g}")
            last[name] = float(values[-1])
        for name in states:
            bad = np.flatnonzero(~np.isfinite(chunk.block(name)).all(axis=1))
            if len(bad):
                _damaged(path, line + int(bad[0]), f"{name} is not finite")
        line += chunk.rows


def _damaged(path: Path, line: int, what: str) -> None:
    raise TeleopError(
        f"{str(path)!r} line {line}: {what}; the log is damaged (or its rows were moved): "
        "give the folder as teleop wrote it, or run it again"
    )


def _parse(lines: list[str], width: int, path: Path, first_line: int) -> np.ndarray:
    try:
        block = np.loadtxt(lines, delimiter=",", ndmin=2)
    except ValueError:
        raise TeleopError(
            f"{str(path)!r} is damaged in lines {first_line}-{first_line + len(lines) - 1} "
            f"(a row that is not {width} numbers): the run is damaged; run it again"
        ) from None
    if block.shape[1] != width:
        raise TeleopError(
            f"{str(path)!r} near line {first_line}: rows of {block.shape[1]} values, "
            f"the layout has {width}"
        )
    return block
