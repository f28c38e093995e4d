"""One sweep point, run on a worker into its own run folder, written atomically.

The folder is staged beside its target and renamed into place when the point is done
(:class:`~teleop.cli.output_folder.OutputFolder`), so a sweep that is stopped keeps every
finished point and no half-written one. The files are those of ``teleop run`` (written by
:func:`~teleop.cli.run_command.write_run`): ``summary.json`` and ``config.toml``, and
``log.csv`` with ``layout.json`` when asked. A point that raises is a result too: its folder
holds ``config.toml`` and ``failure.json`` (the cause and the traceback).
"""

from __future__ import annotations

import json
import time
import traceback
from pathlib import Path
from typing import NamedTuple

from teleop.cli.output_folder import OutputFolder
from teleop.cli.run_command import write_run
from teleop.configs.pair_config import PairConfig
from teleop.simulation.run_folder import CONFIG_FILE
from teleop.simulation.scenario import Scenario
from teleop.sweep.files import FAILURE_FILE


class PointOutcome(NamedTuple):
    """What a worker reports of a point (the figures are in its folder).

    Attributes:
        id: The point's id.
        failed: The exception, as ``"Type: message"`` (None: the run ended, maybe diverged).
        diverged: The divergence cause (None: ran to the end, or failed).
        wall_clock_s: Time the point took on its worker [s], building and writing included.
    """

    id: str
    failed: str | None
    diverged: str | None
    wall_clock_s: float


def run_point(data: dict, source: str, target: str, logs: bool = False) -> PointOutcome:
    """Build, run and write one point into ``target`` (a worker's task).

    Args:
        data: The point's config table (validated by the sweep's plan).
        source: Where the base config came from (for messages).
        target: The point's folder (``DIR/points/<id>``); replaced if it exists.
        logs: Write ``log.csv`` (and ``layout.json``) too.
    """
    start = time.perf_counter()

    def fill(staging: Path) -> tuple[str | None, str | None]:
        config = PairConfig.from_dict(data, source)
        try:
            scenario = Scenario.from_config(config)
            result = scenario.run()
            write_run(scenario, result, staging, plots=False, log=logs)
            return None, None if result.diverged is None else result.diverged.cause
        except Exception as err:  # noqa: BLE001 - a point that raises is a result of the sweep
            failed = f"{type(err).__name__}: {err}"
            _write_failure(staging, config, failed, traceback.format_exc())
            return failed, None

    _, (failed, diverged) = OutputFolder(Path(target), replace=True).write(fill)
    return PointOutcome(Path(target).name, failed, diverged, time.perf_counter() - start)


def _write_failure(folder: Path, config: PairConfig, cause: str, trace: str) -> None:
    for stale in folder.iterdir():  # whatever the failed writer left
        if stale.is_file():
            stale.unlink()
    (folder / CONFIG_FILE).write_text(config.to_toml())
    (folder / FAILURE_FILE).write_text(json.dumps({"cause": cause, "traceback": trace}) + "\n")
