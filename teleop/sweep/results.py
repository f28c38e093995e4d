"""The results table of a sweep: one row per point, from the point folders.

Each row holds the point's id and status, its axis values (a list whose entries are all
equal is shown as that number, e.g. ``walls.0.stiffness = [15, 15]`` as 15.0; any other list
as JSON text), and the summary figures of its run (SI units in the column names; NaN where a
figure does not exist, e.g. ``W_link_min_J`` without a link). The table goes to
``results.parquet`` and ``results.csv``.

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

import json
import math
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.csv as pa_csv
import pyarrow.parquet as pq

from teleop.simulation.run_folder import SUMMARY_FILE, read_summary
from teleop.sweep.plan import Point
from teleop.sweep.point_run import FAILURE_FILE

PARQUET_FILE = "results.parquet"
CSV_FILE = "results.csv"
STATUSES = ("stable", "unstable", "diverged", "failed")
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


def point_row(point: Point, folder: Path, lost: str | None = None) -> dict[str, Any] | None:
    """The row of a point from its folder (None: not run yet; ``lost``: its worker's error)."""
    row: dict[str, Any] = {"point": point.id} | {k: axis_value(v) for k, v in point.values.items()}
    if (folder / SUMMARY_FILE).is_file():
        row |= figures(read_summary(folder / SUMMARY_FILE)) | {"failed": False}
    elif (folder / FAILURE_FILE).is_file() or lost is not None:
        cause = lost or json.loads((folder / FAILURE_FILE).read_text())["cause"]
        row |= {"diverged": False, "cause": cause} | dict.fromkeys(NUMBERS, NAN)
        row["failed"] = True
    else:
        return None
    return {"point": row.pop("point"), "status": status(row)} | row


def write_table(rows: list[dict[str, Any]], out: Path) -> pa.Table:
    """Write ``results.parquet`` and ``results.csv`` into ``out`` (each through a temp file)."""
    table = pa.Table.from_pylist(rows)
    for name, write in ((PARQUET_FILE, pq.write_table), (CSV_FILE, pa_csv.write_csv)):
        tmp = out / f".{name}.tmp"
        write(table, str(tmp))
        tmp.replace(out / name)
    return table


def read_table(out: Path) -> list[dict[str, Any]]:
    """The rows of ``results.parquet`` in ``out``."""
    return pq.read_table(out / PARQUET_FILE).to_pylist()


def axis_value(value: Any) -> Any:
    """A table cell for an axis value: lists of equal numbers as the number, others as JSON."""
    if isinstance(value, list):
        if value and all(isinstance(v, int | float) for v in value) and len(set(value)) == 1:
            return float(value[0])
        return json.dumps(value)
    return value


def _num(value: Any) -> float:
    return NAN if value is None else float(value)
