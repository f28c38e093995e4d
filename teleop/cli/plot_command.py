"""``teleop plot DIR``: the run's figures as PNG files."""

from __future__ import annotations

import argparse
import os
import shutil
import tempfile
from pathlib import Path

from teleop.cli.commands import add_command
from teleop.cli.output_folder import check_writable
from teleop.errors import ConfigError, WriteError
from teleop.simulation.run_folder import RUN_FILES, load_run
from teleop.simulation.run_log import RunLog
from teleop.user_files import what_is, why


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
    """Read and check the whole run, then write the figures (all of them, or none).

    Exit codes: 0 done, 2 bad input (nothing written), 5 the figures could not be written
    (none was: the folder is as it was).
    """
    folder = load_run(args.run_dir)  # checked before anything is written
    out = Path(args.out) if args.out else folder.path / "plots"
    problem = out_problem(out, folder.path, args.force)
    if problem is not None:
        raise ConfigError(f"--out {str(out)!r} {problem}")
    check_writable(out.absolute(), str(out))
    for path in write_staged(folder.log, out):
        print(path)
    return 0


def write_staged(log: RunLog, out: Path) -> list[Path]:
    """Write the figures into a hidden folder in ``out``, then move each one into ``out``.

    Returns:
        The figures' paths in ``out``.

    Raises:
        WriteError: a figure could not be written (a full disk): none is moved, and ``out``
            is as it was (a folder made for them is removed).
    """
    made = not out.exists()
    try:
        out.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=".plots.partial-", dir=out))
    except OSError as err:
        raise WriteError(f"cannot write the figures into {str(out)!r}: {why(err)}") from None
    try:
        return [Path(shutil.move(p, out / p.name)) for p in write_plots(log, staging)]
    except OSError as err:
        raise WriteError(
            f"cannot write the figures into {str(out)!r}: {why(err)}; none was written"
        ) from None
    finally:
        shutil.rmtree(staging, ignore_errors=True)
        if made and not any(out.iterdir()):
            out.rmdir()


def out_problem(out: Path, run_dir: Path, force: bool) -> str | None:
    """Why the figures cannot go into ``out`` (with the way out), or None.

    The run's own ``plots/`` is redrawn (what ``teleop plot`` is for); any other folder must
    not be a run folder, nor hold PNG files the figures would replace unless ``force``.
    """
    found = what_is(out) if str(out).strip() else "empty"
    if found not in (None, "a folder"):
        return f"is {found}, not a folder; choose another --out"
    if found is None or os.path.realpath(out) == os.path.realpath(run_dir / "plots"):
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
