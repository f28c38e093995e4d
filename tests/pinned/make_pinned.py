"""Compute the pinned summary figures (``figures.json``) from a chosen copy of teleop.

Rerun this ONLY when a change of the figures is intended (a bug fix, a new default), and say
so in the commit: ``tests/test_pinned_figures.py`` holds every later version of the code to
these numbers (1e-9 relative), so regenerating them from changed code would pin the change
instead of catching it. Normally they come from a clean checkout of the reference commit::

    git worktree add /tmp/teleop-ref <commit>
    PYTHONPATH=/tmp/teleop-ref python tests/pinned/make_pinned.py --expect-root /tmp/teleop-ref

The script refuses to run when ``teleop`` is imported from anywhere but ``--expect-root``
(an editable install elsewhere would silently win otherwise). ``NAME ...`` recomputes only
those runs and keeps the others. The runs are listed in ``runs.py``; each takes 10-60 s.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

from runs import RUNS, run

FIGURES = Path(__file__).with_name("figures.json")

# An editable install elsewhere maps ``teleop.urdf`` to its own tree even when PYTHONPATH
# points here; without its finder the URDFs come from ``<root>/urdf`` (urdf_loading's fallback).
sys.meta_path[:] = [f for f in sys.meta_path if "__editable__" not in getattr(f, "__module__", "")]


def _reference(root: Path) -> dict:
    import teleop

    where = Path(teleop.__file__).resolve()
    if root.resolve() not in where.parents:
        sys.exit(
            f"make_pinned: teleop is imported from {where}, not from {root}; set PYTHONPATH={root}"
        )
    commit = subprocess.run(
        ["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    dirty = subprocess.run(
        ["git", "-C", str(root), "status", "--porcelain", "--", "teleop", "urdf"],
        capture_output=True,
        text=True,
    ).stdout.strip()
    return {"commit": commit or None, "clean": dirty == ""}


def _check_imported_from(root: Path) -> None:
    """Every teleop module and the URDF folder in use come from ``root``."""
    from teleop.catalog import packaged_urdf_dir

    files = [Path(m.__file__) for k, m in sys.modules.items() if k.split(".")[0] == "teleop"]
    stray = [
        str(f) for f in [*files, packaged_urdf_dir()] if root.resolve() not in f.resolve().parents
    ]
    if stray:
        sys.exit(f"make_pinned: modules from outside {root}: {stray[:5]}")


def main() -> None:
    """Run the listed configs and write their summaries into ``figures.json``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--expect-root", type=Path, required=True, help="teleop's source tree")
    parser.add_argument("names", nargs="*", help=f"runs to recompute: {', '.join(RUNS)}")
    args = parser.parse_args()
    unknown = sorted(set(args.names) - set(RUNS))
    if unknown:
        sys.exit(f"make_pinned: unknown run(s) {unknown}; valid: {', '.join(RUNS)}")
    reference = _reference(args.expect_root)
    old = json.loads(FIGURES.read_text())["runs"] if FIGURES.exists() else {}
    runs = {}
    for name, spec in RUNS.items():
        if args.names and name not in args.names and name in old:
            runs[name] = old[name]
            continue
        _, result, summary = run(spec)
        if result.diverged is not None:
            sys.exit(f"make_pinned: run {name!r} diverged: {result.diverged.cause}")
        runs[name] = {"spec": spec, "summary": summary}
        print(f"{name}: {summary['duration_s']} s, {summary['wall_clock_s']:.1f} s wall clock")
    _check_imported_from(args.expect_root)
    figures = {"reference": reference, "runs": runs}
    FIGURES.write_text(json.dumps(figures, indent=1, sort_keys=True) + "\n")
    print(f"wrote {FIGURES}")


if __name__ == "__main__":
    main()
