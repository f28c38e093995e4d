"""The result of a run: its log, and whether and why it stopped early."""

from __future__ import annotations

from dataclasses import dataclass

from teleop.simulation.run_log import RunLog


@dataclass(frozen=True)
class Divergence:
    """Why and when a run stopped early."""

    time_s: float
    cause: str


@dataclass(frozen=True)
class RunResult:
    """A finished (or stopped) run; the log holds every tick up to the end or the stop.

    Attributes:
        log: One row per control tick.
        diverged: None, or when and why the run stopped.
        wall_clock_s: Time the run took [s].
        interrupted: The run was stopped on request before its duration.
    """

    log: RunLog
    diverged: Divergence | None
    wall_clock_s: float
    interrupted: bool = False
