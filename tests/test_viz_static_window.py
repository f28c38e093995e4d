"""What the static HTML page takes from meshcat: its viewer script and the names the page calls.

`teleop.viz.static_window` embeds meshcat's own ``main.min.js`` and drives it by the viewer
class and the command method that meshcat's live page uses; a meshcat release that renames
them would give blank pages, so the names are checked here against the installed meshcat.
"""

from __future__ import annotations

from pathlib import Path

from meshcat.servers.zmqserver import VIEWER_ROOT


def test_meshcats_viewer_script_has_the_viewer_and_the_command_method_the_page_calls():
    script = (Path(VIEWER_ROOT) / "main.min.js").read_text(encoding="utf-8")
    assert "handle_command_bytearray" in script
    assert "Viewer" in script
