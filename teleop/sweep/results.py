"""The results table of a sweep: one row per point, from the point folders.

Each row holds the point's id and status, its axis values (one cell type per axis, decided
over all the sweep's points: numbers if every value of the axis is a number or a list of one
repeated number, e.g. ``walls.0.stiffness = [15, 15]`` as 15.0; the values themselves if they
are all strings (or all booleans); otherwise JSON text for every value of the axis, so that
``[[15, 15], [15, 150]]`` is ``"[15, 15]"`` and ``"[15, 150]"``), and the summary figures of
its run (SI units in the column names; NaN where a figure does not exist, e.g.
``W_link_min_J`` without a link). The table goes to ``results.parquet`` and ``results.csv``.

Status of a point:

* ``failed``: the point raised (``cause`` holds the exception) or its worker was lost;
* ``diverged``: the simulator stopped it (``cause`` holds the divergence cause);
* ``unstable``: it ran to the end but the link generated energy (without tanks:
  ``-W_link_min_J`` above ``W_LINK_TOL`` of the run's total absolute work, so that the tick of
  sample-and-hold of a zero-delay link, ~1e-5 J on the paper pair, does not count), a tank ran
  empty (``H_min_J < 0``), torques saturated or a joint left its range;
* ``stable``: none of these.
"""

from __future__ import annotations

import contextlib
import json
import math
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.csv as pa_csv
import pyarrow.parquet as pq

from teleop.errors import ConfigError, TeleopError
from teleop.simulation.run_folder import SUMMARY_FILE, read_summary
from teleop.sweep.plan import Point
from teleop.sweep.point_run import FAILURE_FILE
from teleop.user_files import MiB, is_file, read_bytes, read_json

PARQUET_FILE = "results.parquet"
CSV_FILE = "results.csv"
STATUSES = ("stable", "unstable", "diverged", "failed")
FAILURE_LIMIT = 4 * MiB  # the most a point's failure.json may hold [bytes] (its traceback)
RESULTS_LIMIT = 1 << 30  # the most a results.parquet may hold [bytes] (100,000 points: ~50 MiB)
REBUILD = "'teleop sweep DIR/sweep.toml --out DIR --resume' writes it again from the points"
#: Energy the link may generate, as a fraction of the run's total absolute work, before a
#: point counts as unstable [-].
W_LINK_TOL = 0.01
NAN = math.nan
#: The numeric figures of a row (NaN for a failed point).
NUMBERS = (
    "diverged_time_s",
    "simulated_s",
    "coordination_error_max_m",
    "coordination_error_rms_m",
    "coordination_error_final_m",
    "coordination_error_settled_m",
    "delayed_coordination_error_rms_m",
    "W_link_min_J",
    "E_pc_J",
    "H_min_J",
    "max_abs_tau1_Nm",
    "max_abs_tau2_Nm",
    "saturated_ticks",
    "joint_limit_excess_rad",
    "wall_contact_s",
    "max_wall_force_N",
    "energy_residual_rel",
    "total_abs_work_J",
    "wall_clock_s",
)


def figures(summary: dict) -> dict[str, Any]:
    """The table's figures of one run summary (flat; NaN where the run has no such figure)."""
    err, events, link = summary["coordination_error_m"], summary["events"], summary.get("link")
    delayed = summary.get("delayed_coordination_error_m") or {}
    diverged = summary["diverged"]
    tank = (link or {}).get("H_J") or {}
    return {
        "diverged": diverged is not None,
        "cause": "" if diverged is None else diverged["cause"],
        "diverged_time_s": NAN if diverged is None else diverged["time_s"],
        "simulated_s": summary["duration_s"],
        "coordination_error_max_m": err["max"],
        "coordination_error_rms_m": err["rms"],
        "coordination_error_final_m": err["final"],
        "coordination_error_settled_m": _num(err["settled"]),
        "delayed_coordination_error_rms_m": _num(delayed.get("rms")),
        "W_link_min_J": NAN if link is None else link["W_link_J"]["min"],
        "E_pc_J": NAN if link is None else link["E_pc_J"],
        "H_min_J": _num(tank.get("min")),
        "max_abs_tau1_Nm": summary["max_abs_tau1_Nm"],
        "max_abs_tau2_Nm": summary["max_abs_tau2_Nm"],
        "saturated_ticks": events["saturated_ticks"],
        "joint_limit_excess_rad": events["joint_limit_excess_rad"],
        "wall_contact_s": summary["wall_contact_s"],
        "max_wall_force_N": summary["max_wall_force_N"],
        "energy_residual_rel": summary["energy"]["balance_residual_rel"],
        "total_abs_work_J": summary["energy"]["total_abs_work_J"],
        "wall_clock_s": summary["wall_clock_s"],
    }


def status(row: dict[str, Any]) -> str:
    """``stable``, ``unstable``, ``diverged`` or ``failed`` (see the module docstring)."""
    if row.get("failed"):
        return "failed"
    if row["diverged"]:
        return "diverged"
    tolerance = W_LINK_TOL * row["total_abs_work_J"]
    link_generates = row["W_link_min_J"] < -tolerance and math.isnan(row["H_min_J"])
    if (
        link_generates
        or row["H_min_J"] < 0.0
        or row["saturated_ticks"] > 0
        or row["joint_limit_excess_rad"] > 0.0
    ):
        return "unstable"
    return "stable"


def point_row(
    point: Point, cells: dict[str, Any], folder: Path, lost: str | None = None
) -> dict[str, Any] | None:
    """The row of a point from its folder (None: not run yet; ``lost``: its worker's error).

    Args:
        point: The point.
        cells: Its axis cells (from :func:`axis_cells`).
        folder: Its folder (``DIR/points/<id>``).
        lost: The error of its Dask task, when its worker was lost.
    """
    row: dict[str, Any] = {"point": point.id} | cells
    result = None if lost is not None else point_result(folder)
    if isinstance(result, dict):
        row |= figures(result) | {"failed": False}
    elif isinstance(result, str) or lost is not None:
        row |= {"diverged": False, "cause": lost or result} | dict.fromkeys(NUMBERS, NAN)
        row["failed"] = True
    else:
        return None
    return {"point": row.pop("point"), "status": status(row)} | row


def point_result(folder: Path) -> dict | str | None:
    """What a point folder holds: its run's summary, the cause it failed of, or None.

    None for a folder that holds neither in a form that reads back (empty, a loop of links,
    a damaged ``summary.json`` or ``failure.json``): the point is not finished, and
    ``--resume`` runs it again.
    """
    try:
        if is_file(folder / SUMMARY_FILE):
            summary = read_summary(folder / SUMMARY_FILE)
            figures(summary)  # (every figure the table takes is there)
            return summary
        if is_file(folder / FAILURE_FILE):
            failure = read_json(folder / FAILURE_FILE, FAILURE_FILE, FAILURE_LIMIT)
            return failure["cause"] if isinstance(failure.get("cause"), str) else None
    except (TeleopError, KeyError, TypeError, AttributeError):
        return None
    return None


def write_table(rows: list[dict[str, Any]], out: Path) -> pa.Table:
    """Write ``results.parquet`` and ``results.csv`` into ``out`` (each through a temp file)."""
    table = pa.Table.from_pylist(rows)
    for name, write in ((PARQUET_FILE, pq.write_table), (CSV_FILE, pa_csv.write_csv)):
        tmp = out / f".{name}.tmp"
        try:
            write(table, str(tmp))
            tmp.replace(out / name)
        finally:  # a failed or stopped write leaves no temp file (it would bar --resume)
            with contextlib.suppress(OSError):
                tmp.unlink(missing_ok=True)
    return table


def read_table(out: Path, keys: tuple[str, ...] = ()) -> list[dict[str, Any]]:
    """The rows of ``results.parquet`` in ``out``, checked to be a sweep's results table.

    Args:
        out: The sweep folder.
        keys: The sweep's axes: columns the table must hold, with ``status``.

    Raises:
        ConfigError: not a Parquet file (or above :data:`RESULTS_LIMIT` bytes), or no table
            of a sweep's results (a column missing, a status teleop does not write, no row).
    """
    path = out / PARQUET_FILE
    name = f"{str(path)!r}"
    data = read_bytes(path, name, RESULTS_LIMIT)
    try:
        rows = pq.read_table(pa.BufferReader(data)).to_pylist()
    except (pa.ArrowException, OSError, ValueError) as err:
        raise ConfigError(f"{name} is not a Parquet table ({err}); {REBUILD}") from None
    problem = _table_problem(rows, ("status", *keys))
    if problem is not None:
        raise ConfigError(f"{name} is not this sweep's results table ({problem}); {REBUILD}")
    return rows


def _table_problem(rows: list[dict[str, Any]], columns: tuple[str, ...]) -> str | None:
    """What makes ``rows`` no results table with ``columns`` (None: they are one)."""
    if not rows:
        return "it holds no row"
    missing = [c for c in columns if c not in rows[0]]
    if missing:
        return f"it has no column {missing[0]!r}"
    odd = sorted({str(row["status"]) for row in rows} - set(STATUSES))
    return f"it holds the status {odd[0]!r}" if odd else None


def axis_cells(points: list[Point]) -> dict[str, dict[str, Any]]:
    """The axis cells of every point (point id -> key -> cell), one cell type per axis.

    The type is decided over all the points, not the finished ones, so that a resumed sweep's
    table has the same columns as the first one's (see the module docstring).
    """
    keys = list(dict.fromkeys(k for p in points for k in p.values))
    columns = {k: column_cells([p.values[k] for p in points]) for k in keys}
    return {p.id: {k: columns[k][i] for k in keys} for i, p in enumerate(points)}


def column_cells(values: list[Any]) -> list[Any]:
    """The cells of one axis's values, all of one type (numbers, strings or booleans, or JSON).

    ``[[15, 15], [150, 150]]`` gives ``[15.0, 150.0]``; ``[[15, 15], [15, 150]]`` gives
    ``["[15, 15]", "[15, 150]"]``; ``["none", "tank"]`` stays as it is.
    """
    numbers = [_number(v) for v in values]
    if all(n is not None for n in numbers):
        return numbers
    if all(isinstance(v, str) for v in values) or all(isinstance(v, bool) for v in values):
        return list(values)
    return [json.dumps(v) for v in values]


def _number(value: Any) -> int | float | None:
    """A number as itself, a list of one repeated number as a float, anything else None."""
    if _plain_number(value):
        return value
    if isinstance(value, list) and value and all(_plain_number(v) for v in value):
        return float(value[0]) if len(set(value)) == 1 else None
    return None


def _plain_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _num(value: Any) -> float:
    return NAN if value is None else float(value)
