"""``teleop replay DIR``: play a saved run back in the meshcat viewer."""

from __future__ import annotations

import argparse
import time
import webbrowser


def add_parser(sub) -> None:
    """Register ``replay`` on the sub-command parser."""
    p = sub.add_parser("replay", help="play a saved run back in a meshcat viewer (headless)")
    p.add_argument("run_dir", help="a folder written by 'teleop run'")
    p.add_argument("--speed", type=float, default=1.0, help="speed factor (2: twice real time)")
    p.add_argument("--loop", action="store_true", help="play again and again until Ctrl-C")
    p.add_argument("--open", action="store_true", help="open the viewer in a browser")
    p.add_argument(
        "--hold",
        action="store_true",
        help="after playing, keep the viewer open on the last frame until Ctrl-C",
    )
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Load the run, print the viewer's URL, play it."""
    from teleop.viz.replay import load_run, replay, scene_for

    scenario, log = load_run(args.run_dir)
    scene = scene_for(scenario)
    print(f"viewer: {scene.url}", flush=True)
    if args.open:
        webbrowser.open(scene.url)
    try:
        frames = replay(scene, log, speed=args.speed, loop=args.loop)
        print(f"replayed {frames} frames of {log.column('t')[-1]:.2f} s", flush=True)
        if args.hold:
            print("holding the viewer open; Ctrl-C to quit", flush=True)
            while True:
                time.sleep(1.0)
    finally:
        scene.close()
    return 0
