"""Helpers of the viewer tests: the scene a static viewer recorded."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import umsgpack

from teleop.viz.static_window import StaticWindow


def scene_paths(window: StaticWindow) -> dict[str, dict]:
    """The recorded scene's commands by node path (decoded from the window's msgpack)."""
    decoded = [umsgpack.unpackb(c) for c in window.commands()]
    return {c["path"]: c for c in decoded if c["type"] == "set_object"}


def written_run(tmp_path_factory, name: str, *args: str) -> Path:
    """``teleop run ARGS --out RUN`` in a fresh folder, as a user runs it; the folder RUN."""
    out = tmp_path_factory.mktemp("run") / name
    proc = subprocess.run(
        [sys.executable, "-m", "teleop", "run", *args, "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=out.parent,
    )
    assert proc.returncode == 0, proc.stderr
    return out
