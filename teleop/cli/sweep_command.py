"""``teleop sweep SPEC`` and ``teleop sweep-plot DIR``: many runs on Dask, and their maps."""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from teleop.cli.commands import add_command
from teleop.cli.stop_request import stop_if_requested
from teleop.errors import ConfigError, WriteError
from teleop.extras import require

if TYPE_CHECKING:
    from teleop.sweep.plan import Point
    from teleop.sweep.spec import SweepSpec

EXIT_INTERRUPTED = 130


def add_parser(sub) -> None:
    """Register ``sweep`` and ``sweep-plot`` on the sub-command parser."""
    p = add_command(sub, "sweep")
    p.add_argument("spec", help="a sweep spec (TOML), or a shipped one: delay_stability, ...")
    p.add_argument("--out", default=None, help="sweep folder (default: sweeps/NAME-STAMP)")
    p.add_argument(
        "--workers", type=int, default=None, help="LocalCluster processes (default: cores)"
    )
    p.add_argument("--scheduler", default=None, help="run on the cluster at tcp://HOST:PORT")
    p.add_argument("--resume", action="store_true", help="finish a sweep in --out")
    p.add_argument("--logs", action="store_true", help="write each point's log.csv")
    p.add_argument("--no-plots", action="store_true", help="do not draw the maps at the end")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(handler=sweep)
    q = add_command(sub, "sweep-plot")
    q.add_argument("folder", help="a folder written by 'teleop sweep'")
    q.set_defaults(handler=sweep_plot)


def sweep(args: argparse.Namespace) -> int:
    """Check everything, run the points, write the table and the maps.

    Exit codes: 0 done (failed or diverged points are results), 2 bad input (nothing
    written), 5 the table or the maps could not be written (the finished points are kept;
    ``--resume`` rebuilds the table), 130 interrupted (every finished point is kept;
    ``--resume`` finishes it).
    """
    require("sweep", "teleop sweep")
    from teleop.sweep.runner import dask_client, run_sweep, warm_up_any

    spec, out, points = _checked(args)
    print(f"teleop sweep {spec.name}: {len(points)} points checked; into {out}", flush=True)
    if args.scheduler is None:
        warm_up_any(points)  # a point that raises here fails on its worker, with its cause
    workers = args.workers or os.cpu_count() or 1
    try:
        stop_if_requested()  # a signal that came while the modules were imported
        with dask_client(workers, args.scheduler) as client:
            stop_if_requested()  # a signal that came while Dask was imported and started
            report = run_sweep(spec, points, out, client, logs=args.logs, progress=not args.quiet)
    except KeyboardInterrupt:
        _print_interrupted(out)
        return EXIT_INTERRUPTED
    print(
        f"teleop sweep {spec.name}: {report.ran} points run, {report.skipped} skipped "
        f"(already finished), {report.failed} failed, {report.diverged} diverged, "
        f"in {report.wall_clock_s:.1f} s; results in {out / 'results.parquet'}"
    )
    if not args.no_plots:
        _plot(out)
    return 0


def _print_interrupted(out: Path) -> None:
    """The one line of a stopped sweep; it points to ``--resume`` once ``DIR`` was written."""
    from teleop.sweep.files import SWEEP_FILE

    if not (out / SWEEP_FILE).is_file():  # stopped before the sweep folder was written
        print("teleop sweep: interrupted", file=sys.stderr)
        return
    print(
        f"teleop sweep: interrupted; the finished points are kept in {out} "
        "(run again with --resume to finish)",
        file=sys.stderr,
    )


def _checked(args: argparse.Namespace) -> tuple[SweepSpec, Path, list[Point]]:
    """The spec, the absolute ``--out`` and the points, all checked; nothing is written.

    With ``--resume`` on a sweep folder, the folder's spec and points must be this sweep's.
    """
    from teleop.sweep.maps import check_plot
    from teleop.sweep.plan import plan
    from teleop.sweep.resume import check_points, check_same_spec
    from teleop.sweep.spec import SweepSpec
    from teleop.sweep.sweep_folder import check_address, check_out

    spec = SweepSpec.load(args.spec)
    check_plot(spec)
    if args.workers is not None and (args.workers < 1 or args.scheduler is not None):
        raise ConfigError(
            f"--workers {args.workers}: give a number of processes >= 1, and only without "
            "--scheduler (the cluster has its own workers)"
        )
    if args.scheduler is not None:
        check_address(args.scheduler)
    if args.out is not None and not args.out.strip():
        raise ConfigError("--out is empty; give a folder name, e.g. --out sweeps/mine")
    out = Path(args.out or f"sweeps/{spec.name}-{time.strftime('%Y%m%d-%H%M%S')}").absolute()
    check_out(out, args.resume, args.out)
    resuming = args.resume and out.is_dir() and any(out.iterdir())
    if resuming:
        check_same_spec(out, spec)
    points = plan(spec)
    if resuming:
        check_points(out, points, spec.source)
    return spec, out, points


def sweep_plot(args: argparse.Namespace) -> int:
    """Draw the maps of a sweep folder into ``DIR/plots``."""
    from teleop.cli.output_folder import writable
    from teleop.simulation.run_folder import SUMMARY_FILE, checked_folder
    from teleop.user_files import is_file

    require("sweep", "teleop sweep-plot")
    folder = checked_folder(args.folder, "a folder written by 'teleop sweep'")
    if is_file(folder / SUMMARY_FILE):
        raise ConfigError(
            f"{args.folder!r} is a run folder, not a sweep: 'teleop plot {args.folder}' draws "
            "its figures"
        )
    plots = folder / "plots"
    into = plots if plots.is_dir() else folder
    if not writable(into):
        raise ConfigError(
            f"{str(into)!r} is read-only: the maps are drawn into {str(plots)!r}; make it "
            "writable (chmod u+w) to draw them"
        )
    _plot(folder)
    return 0


def _plot(out: Path) -> None:
    from teleop.sweep.maps import write_maps

    try:
        pngs = write_maps(out)
    except OSError as err:
        raise WriteError(
            f"cannot draw the maps into {str(out / 'plots')!r}: {err.strerror or err}; "
            f"the results are kept in {str(out)!r} and 'teleop sweep-plot {out}' draws them"
        ) from None
    for png in pngs:
        print(f"  {png}")
