"""``teleop plot DIR``: the run's figures as PNG files."""

from __future__ import annotations

import argparse
from pathlib import Path

from teleop.cli.commands import add_command
from teleop.errors import ConfigError
from teleop.simulation.run_folder import RUN_FILES, load_run
from teleop.simulation.run_log import RunLog


def add_parser(sub) -> None:
    """Register ``plot`` on the sub-command parser."""
    p = add_command(sub, "plot")
    p.add_argument("run_dir", help="a folder written by 'teleop run'")
    p.add_argument(
        "--out", default=None, help="where to write (default: RUN_DIR/plots, its figures redrawn)"
    )
    p.add_argument("--force", action="store_true", help="replace PNG files already in --out")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Read and check the whole run, then write the figures."""
    folder = load_run(args.run_dir)  # checked before anything is written
    out = Path(args.out) if args.out else folder.path / "plots"
    problem = out_problem(out, folder.path, args.force)
    if problem is not None:
        raise ConfigError(f"--out {str(out)!r} {problem}")
    try:
        paths = write_plots(folder.log, out)
    except OSError as err:
        raise ConfigError(f"cannot write the figures into {str(out)!r}: {err.strerror}") from None
    for path in paths:
        print(path)
    return 0


def out_problem(out: Path, run_dir: Path, force: bool) -> str | None:
    """Why the figures cannot go into ``out`` (with the way out), or None.

    The run's own ``plots/`` is redrawn (what ``teleop plot`` is for); any other folder must
    not be a run folder, nor hold PNG files the figures would replace unless ``force``.
    """
    if not str(out).strip() or (out.exists() and not out.is_dir()):
        return "is not a folder; choose another --out"
    if not out.is_dir() or out.resolve() == (run_dir / "plots").resolve():
        return None
    if any((out / name).exists() for name in RUN_FILES):
        return "is a run folder; give its plots folder or another --out"
    if any(out.glob("*.png")) and not force:
        return "holds PNG files the figures would replace; give a new folder, or --force"
    return None


def write_plots(log: RunLog, out_dir) -> list[Path]:
    """Write the figures (matplotlib is imported only here, when plots are wanted)."""
    from teleop.viz.plots import write_figures

    return write_figures(log, out_dir)
