"""``teleop replay DIR``: play a saved run in the meshcat viewer, or write it as one HTML file."""

from __future__ import annotations

import argparse
import os
import sys
import time
import webbrowser
from pathlib import Path

from teleop.cli.commands import add_command
from teleop.cli.output_folder import writable
from teleop.cli.stop_request import stop_if_requested
from teleop.extras import require
from teleop.user_files import what_is

EXIT_BAD_INPUT = 2


def add_parser(sub) -> None:
    """Register ``replay`` on the sub-command parser."""
    p = add_command(sub, "replay")
    p.add_argument("run_dir", help="a folder written by 'teleop run'")
    p.add_argument("--speed", type=float, default=1.0, help="speed factor (2: twice real time)")
    p.add_argument("--loop", action="store_true", help="play again and again until Ctrl-C")
    p.add_argument("--open", action="store_true", help="open the viewer in a browser")
    p.add_argument(
        "--hold",
        action="store_true",
        help="after playing, keep the viewer open on the last frame until Ctrl-C",
    )
    p.add_argument(
        "--html",
        metavar="FILE",
        help="write the run as one self-contained HTML animation (play, pause, scrub) and exit",
    )
    p.add_argument("--force", action="store_true", help="replace an existing --html file")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Load the run; write it as HTML, or print the viewer's URL and play it."""
    require("viz", "teleop replay")
    from teleop.viz.replay import check_speed, load_run

    problem = None if args.html is None else html_problem(Path(args.html), args.run_dir, args.force)
    if problem is not None:
        print(f"teleop replay: --html {args.html!r}: {problem}", file=sys.stderr)
        return EXIT_BAD_INPUT
    check_speed(args.speed)
    scenario, log = load_run(args.run_dir)
    if args.html is not None:
        from teleop.viz.animation import write_html

        path = write_html(scenario, log, args.html)
        size_mb = path.stat().st_size / 1e6
        print(f"wrote {path} ({size_mb:.1f} MB): open it in a browser, no server needed")
        return 0
    return _play(scenario, log, args)


def html_problem(path: Path, run_dir: str | Path, force: bool = False) -> str | None:
    """Why the HTML animation cannot be written at ``path`` (with the way out), or None.

    Never into the run folder ``run_dir`` (as written or through a link: it would replace
    the run's own files), never into a read-only folder (as ``teleop run --out``), and
    never over an existing file unless ``force``.
    """
    found = what_is(path)
    if found not in (None, "a file"):
        return f"is {found}; give a file name (e.g. run.html)"
    folder = Path(os.path.realpath(path)).parent
    if what_is(folder) != "a folder":
        return "its folder does not exist; give a file in an existing folder"
    if not writable(folder):
        return (
            f"its folder {str(folder)!r} is read-only; give a file in another folder, or make "
            "it writable"
        )
    if _inside(path, Path(run_dir)):
        return (
            f"is inside the run folder {str(run_dir)!r} (it would replace the run's files); "
            "give a file outside it (e.g. run.html)"
        )
    if found is not None and not force:
        return "exists; give another file name, or --force to replace it"
    return None


def _inside(path: Path, folder: Path) -> bool:
    """Whether ``path`` lies in ``folder``, as written or once the links are resolved."""
    if what_is(folder) != "a folder":
        return False
    pairs = ((os.path.abspath(path), os.path.abspath(folder)),
             (os.path.realpath(path), os.path.realpath(folder)))  # fmt: skip
    return any(inner == outer or Path(outer) in Path(inner).parents for inner, outer in pairs)


def _play(scenario, log, args: argparse.Namespace) -> int:
    from teleop.viz.replay import frame_run, replay, scene_for

    scene = scene_for(scenario)
    frame_run(scene, log)
    print(f"viewer: {scene.url}", flush=True)
    if args.open:
        webbrowser.open(scene.url)
    try:
        stop_if_requested()  # a signal that came while the modules were imported
        frames = replay(scene, log, speed=args.speed, loop=args.loop)
        print(f"replayed {frames} frames of {log.column('t')[-1]:.2f} s", flush=True)
        if args.hold:
            print("holding the viewer open; Ctrl-C to quit", flush=True)
            while True:
                stop_if_requested()
                time.sleep(1.0)
    finally:
        scene.close()
    return 0
