"""The check of an operator path CSV (``operator.csv``) before a run is built."""

from __future__ import annotations

import csv
import io
import itertools
import math
from pathlib import Path

from teleop.configs.config_errors import where_note
from teleop.errors import ConfigError
from teleop.user_files import MiB, read_text

#: The most an operator path CSV may hold [bytes] (a 1 kHz path of 10 min is about 20 MiB).
OPERATOR_CSV_LIMIT = 32 * MiB


def check_operator_csv(path: str | Path, k: int, source: str = "<dict>") -> None:
    """Check a CSV of t [s], x_0 .. x_{k-1} [m]: rectangular, finite, times increasing.

    An optional header row and ``#`` comment lines are allowed. The file must be a regular
    file of at most :data:`OPERATOR_CSV_LIMIT` bytes (not a device or a FIFO).

    Args:
        path: The CSV file.
        k: The task's position coordinates.
        source: Where ``operator.csv`` was given (a config file, or the changes to one).

    Raises:
        ConfigError: one line naming the file, the line and what is wrong.
    """
    name = f"operator.csv {str(path)!r}{where_note(source)}"
    text = read_text(path, name, OPERATOR_CSV_LIMIT)
    rows = (
        (n, row)
        for n, row in enumerate(csv.reader(io.StringIO(text)), start=1)
        if row and not row[0].lstrip().startswith("#")
    )
    first = next(rows, None)
    if first is not None and _numeric(first[1][0]):
        rows = itertools.chain([first], rows)  # (else a header row, skipped)
    last_t = -math.inf
    for n, row in rows:
        if len(row) != k + 1:
            raise ConfigError(
                f"{name} line {n} has {len(row)} fields, expected {k + 1} (t, x_0 .. x_{k - 1})"
            )
        values = [float(v) if _numeric(v) else math.nan for v in row]
        if not all(math.isfinite(v) for v in values):
            raise ConfigError(f"{name} line {n}: every field must be a finite number, got {row}")
        if values[0] <= last_t:
            raise ConfigError(f"{name} line {n}: times must increase, got t = {values[0]}")
        last_t = values[0]
    if last_t == -math.inf:
        raise ConfigError(f"{name} holds no rows of t, x_0 .. x_{k - 1}")


def _numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
