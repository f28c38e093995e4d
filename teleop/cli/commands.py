"""The ``teleop`` sub-commands: name, the module that implements it and its one-line help.

Read without importing any command module, so that ``teleop --help`` and the parsing of a
command line load only the command that is asked for (``teleop list`` does not import
Pinocchio, numba or MuJoCo).
"""

from __future__ import annotations

from typing import NamedTuple


class Command(NamedTuple):
    """One sub-command: the module under ``teleop.cli`` that registers it, and its help."""

    module: str
    help: str


COMMANDS: dict[str, Command] = {
    "inspect": Command(
        "inspect_command",
        "print a robot's joints, frames, limits, masses, and M, x, J at a configuration",
    ),
    "list": Command(
        "list_command", "list the shipped configs and sweeps, and the robots teleop can load"
    ),
    "run": Command(
        "run_command", "simulate a master-slave pair from a config, or from --master/--slave"
    ),
    "replay": Command("replay_command", "play a saved run back in a meshcat viewer (headless)"),
    "plot": Command("plot_command", "write a run's figures (the paper's Figs. 4-9, energy) as PNG"),
    "summary": Command("summary_command", "print the headline figures of a run folder"),
    "bench": Command("bench_command", "time the control step against its Pinocchio baseline"),
    "sweep": Command("sweep_command", "run a config over a grid or random points of keys, on Dask"),
    "sweep-plot": Command("sweep_command", "draw the stability maps and curves of a sweep folder"),
    "site": Command("site_command", "run the master or the slave site as a process over UDP"),
    "merge": Command("merge_command", "join a master site's and a slave site's run folders"),
}


def add_command(sub, name: str):
    """The sub-command parser of ``name`` with its help from :data:`COMMANDS`."""
    return sub.add_parser(name, help=COMMANDS[name].help)
