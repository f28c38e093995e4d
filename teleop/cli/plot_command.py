"""``teleop plot DIR``: the run's figures as PNG files."""

from __future__ import annotations

import argparse
from pathlib import Path

from teleop.errors import ConfigError
from teleop.simulation.run_log import RunLog


def add_parser(sub) -> None:
    """Register ``plot`` on the sub-command parser."""
    p = sub.add_parser("plot", help="write a run's figures (the paper's Figs. 4-9, energy) as PNG")
    p.add_argument("run_dir", help="a folder written by 'teleop run'")
    p.add_argument("--out", default=None, help="where to write (default: RUN_DIR/plots)")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Read the log and write the figures."""
    log_path = Path(args.run_dir) / "log.csv"
    if not log_path.is_file():
        raise ConfigError(
            f"{args.run_dir!r} holds no log.csv: give a folder written by 'teleop run'"
        )
    paths = write_plots(RunLog.read_csv(log_path), args.out or Path(args.run_dir) / "plots")
    for path in paths:
        print(path)
    return 0


def write_plots(log: RunLog, out_dir) -> list[Path]:
    """Write the figures (matplotlib is imported only here, when plots are wanted)."""
    from teleop.viz.plots import write_figures

    return write_figures(log, out_dir)
