"""Helpers of the viewer tests: the scene a static viewer recorded."""

from __future__ import annotations

import umsgpack

from teleop.viz.static_window import StaticWindow


def scene_paths(window: StaticWindow) -> dict[str, dict]:
    """The recorded scene's commands by node path (decoded from the window's msgpack)."""
    decoded = [umsgpack.unpackb(c) for c in window.commands()]
    return {c["path"]: c for c in decoded if c["type"] == "set_object"}
