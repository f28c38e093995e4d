"""``teleop plot DIR``: the run's figures as PNG files."""

from __future__ import annotations

import argparse
from pathlib import Path

from teleop.errors import ConfigError
from teleop.simulation.run_folder import load_run
from teleop.simulation.run_log import RunLog


def add_parser(sub) -> None:
    """Register ``plot`` on the sub-command parser."""
    p = sub.add_parser("plot", help="write a run's figures (the paper's Figs. 4-9, energy) as PNG")
    p.add_argument("run_dir", help="a folder written by 'teleop run'")
    p.add_argument("--out", default=None, help="where to write (default: RUN_DIR/plots)")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Read and check the whole run, then write the figures."""
    folder = load_run(args.run_dir)  # checked before anything is written
    out = Path(args.out) if args.out else folder.path / "plots"
    if not str(out).strip() or (out.exists() and not out.is_dir()):
        raise ConfigError(f"--out {str(out)!r} is not a folder; choose another --out")
    try:
        paths = write_plots(folder.log, out)
    except OSError as err:
        raise ConfigError(f"cannot write the figures into {str(out)!r}: {err.strerror}") from None
    for path in paths:
        print(path)
    return 0


def write_plots(log: RunLog, out_dir) -> list[Path]:
    """Write the figures (matplotlib is imported only here, when plots are wanted)."""
    from teleop.viz.plots import write_figures

    return write_figures(log, out_dir)
