"""Reading a run folder back (``teleop plot``, ``replay``, ``summary``), checked in full first.

A folder written by ``teleop run`` holds ``log.csv`` with its ``layout.json``,
``summary.json`` and ``config.toml`` (and ``plots/``). :func:`load_run` reads and checks
all of them before a caller writes anything, so a damaged or partial run gives one line
naming what is missing or broken.
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

from teleop.configs.pair_config import PairConfig
from teleop.errors import ConfigError
from teleop.simulation.log_layout import LAYOUT_FILE
from teleop.simulation.run_log import LOG_FILE, RunLog, check_rows
from teleop.sweep.files import FAILURE_FILE
from teleop.sweep.files import SWEEP_FILE as SWEEP_SPEC_FILE
from teleop.user_files import MiB, read_json, resolved, what_is

SUMMARY_FILE = "summary.json"
#: The most a summary may hold [bytes] (teleop writes a few KiB).
SUMMARY_LIMIT = 4 * MiB
#: The groups of a run's log that hold the arms' states: finite in every row it keeps.
STATES = ("q1", "dq1", "q2", "dq2", "x1", "x2")
CONFIG_FILE = "config.toml"
#: The files every run folder holds.
RUN_FILES = (LOG_FILE, LAYOUT_FILE, SUMMARY_FILE, CONFIG_FILE)


class RunFolder(NamedTuple):
    """A run read back from its folder.

    Attributes:
        path: The folder.
        config: The resolved config the run was made with (repeats it).
        summary: The summary figures (``summary.json``).
        log: The per-tick log.
    """

    path: Path
    config: PairConfig
    summary: dict
    log: RunLog


def load_run(folder: str | Path) -> RunFolder:
    """Read and check a run folder.

    Raises:
        TeleopError: one line naming the folder and what is missing or damaged (a missing
            file, a log that is empty, header-only or truncated, a summary that is not
            JSON, a config that does not validate).
    """
    path = checked_folder(folder)
    missing = [name for name in RUN_FILES if not (path / name).is_file()]
    if missing and (hint := not_a_run(path)) is not None:
        raise ConfigError(hint)
    if missing:
        raise ConfigError(
            f"{str(path)!r} is not a complete run: it holds no {' and no '.join(missing)}; "
            "give a folder written by 'teleop run' (or run it again)"
        )
    if (path / LOG_FILE).stat().st_size == 0:
        raise ConfigError(f"{str(path / LOG_FILE)!r} is empty: the run was not written")
    summary = read_summary(path / SUMMARY_FILE)
    config = PairConfig.load(path / CONFIG_FILE)
    log = RunLog.read(path)
    check_rows(log, path / LOG_FILE, ("t",), STATES)
    _check_length(log, summary, path, config["control_rate_hz"])
    return RunFolder(path, config, summary, log)


def checked_folder(folder: str | Path, what: str = "a folder written by 'teleop run'") -> Path:
    """``folder`` as a path, if it is a folder (one line saying what it is, if it is not).

    Args:
        folder: The folder given.
        what: What to give instead, for the message.

    Raises:
        ConfigError: nothing there, a file, a loop of links, a name too long, ...
    """
    path = Path(folder)
    found = what_is(path)
    if found != "a folder":
        it = "does not exist" if found is None else f"is {found}, not a folder"
        raise ConfigError(f"{str(path)!r} {it}: give {what}")
    return path


def is_sweep_point(folder: str | Path) -> bool:
    """Whether ``folder`` is one point of a sweep (``SWEEP/points/<id>``, beside ``sweep.toml``)."""
    path = resolved(folder, repr(str(folder)))
    return path.parent.name == "points" and (path.parent.parent / SWEEP_SPEC_FILE).is_file()


def not_a_run(path: Path) -> str | None:
    """What a folder that is not a complete run is, with the command that works on it, or None.

    A sweep folder (its maps: ``teleop sweep-plot``), a sweep point run without its log
    (``teleop summary`` prints it; its ``config.toml`` runs it again with a log), a sweep
    point that raised (its ``failure.json``).
    """
    where = str(path)
    if (path / SWEEP_SPEC_FILE).is_file():
        return (
            f"{where!r} is a sweep folder, not a run: 'teleop sweep-plot {where}' draws its "
            f"maps, and each of {str(path / 'points')!r}/<id> is one point"
        )
    if not is_sweep_point(path):
        return None
    if (path / FAILURE_FILE).is_file() and not (path / SUMMARY_FILE).is_file():
        return f"{where!r} is a sweep point that failed: its cause is in {FAILURE_FILE}"
    if not (path / LOG_FILE).is_file():
        return (
            f"{where!r} is a sweep point kept without its log (the sweep ran without --logs): "
            f"'teleop summary {where}' prints its figures; "
            f"'teleop run {str(path / CONFIG_FILE)} --out RUN' runs it again with a log"
        )
    return None


def load_summary(folder: str | Path) -> tuple[Path, dict]:
    """(folder, summary) of a run folder, checked in full (:func:`load_run`).

    A sweep point kept without its log (``teleop sweep`` without ``--logs``) has only its
    ``summary.json`` to show: that is read and checked alone.
    """
    path = checked_folder(folder, "a folder written by 'teleop run' (or a sweep's point)")
    if is_sweep_point(path) and not (path / LOG_FILE).is_file() and (path / SUMMARY_FILE).is_file():
        return path, read_summary(path / SUMMARY_FILE)
    run = load_run(path)
    return run.path, run.summary


def read_summary(path: Path) -> dict:
    """``summary.json`` as a dict (one-line error when it is not a JSON object).

    A regular file of at most :data:`SUMMARY_LIMIT` bytes (:func:`~teleop.user_files.read_json`).
    """
    summary = read_json(path, f"summary {str(path)!r}", SUMMARY_LIMIT)
    if isinstance(summary, dict) and "site" in summary and "duration_s" not in summary:
        raise ConfigError(
            f"{str(path)!r} is one site's summary (a teleop site folder): join the two sites' "
            "folders with 'teleop merge MASTER SLAVE --out RUN' and give RUN"
        )
    if not isinstance(summary, dict) or "duration_s" not in summary:
        raise ConfigError(f"{str(path)!r} is not a run summary (no 'duration_s')")
    return summary


def _check_length(log: RunLog, summary: dict, path: Path, control_rate_hz: float) -> None:
    """The log reaches the time the summary reports (a log cut at a line break parses)."""
    last_t = float(log.last_row()[log.layout.slice("t").start])
    expected = summary["duration_s"]
    if not isinstance(expected, int | float) or abs(last_t - expected) > 0.5 / control_rate_hz:
        raise ConfigError(
            f"{str(path / LOG_FILE)!r} ends at t = {last_t:.6g} s but {SUMMARY_FILE} reports "
            f"{expected!r} s: the log is truncated (or belongs to another run)"
        )
