"""`StaticWindow`: a meshcat window that keeps the scene in memory and writes it as one HTML file.

``meshcat.Visualizer(window=StaticWindow())`` takes the same commands as a live viewer but
starts no server. :meth:`StaticWindow.get_scene` (what ``Visualizer.static_html`` calls)
returns a self-contained page: meshcat's viewer script and every command, decoded in order by
one synchronous script, so the page is complete when its load event fires (meshcat's own
static page decodes each command in a separate promise). Open it from disk; no server needed.
"""

from __future__ import annotations

import base64
import json
from pathlib import Path

import umsgpack
from meshcat.servers.zmqserver import VIEWER_ROOT

_PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title>
<style>body {{margin: 0;}} #meshcat-pane {{width: 100vw; height: 100vh; overflow: hidden;}}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>{viewer_js}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
var commands = {commands};
for (var k = 0; k < commands.length; k++) {{
  var raw = atob(commands[k]);
  var bytes = new Uint8Array(raw.length);
  for (var i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
  viewer.handle_command_bytearray(bytes);
}}
window.teleopCommandsLoaded = commands.length;
</script>
</body>
</html>
"""


class _Node:
    __slots__ = ("object", "transform", "properties")

    def __init__(self):
        self.object: bytes | None = None
        self.transform: bytes | None = None
        self.properties: dict[str, bytes] = {}


class StaticWindow:
    """Stands in for meshcat's ``ViewerWindow``: records the scene, serves no one.

    Args:
        title: The page's title.
    """

    web_url = None  # there is no server to visit

    def __init__(self, title: str = "teleop"):
        self.title = title
        self._nodes: dict[str, _Node] = {}
        self._animation: bytes | None = None

    def send(self, command) -> None:
        """Apply one meshcat command to the recorded scene (the latest state of a node wins)."""
        data = command.lower()
        kind, path = data["type"], data["path"]
        blob = umsgpack.packb(data)
        if kind == "set_animation":
            self._animation = blob
        elif kind == "delete":
            for key in [k for k in self._nodes if k == path or k.startswith(path + "/")]:
                del self._nodes[key]
        elif kind == "set_object":
            node = self._nodes.setdefault(path, _Node())
            node.object, node.properties = blob, {}
        elif kind == "set_transform":
            self._nodes.setdefault(path, _Node()).transform = blob
        elif kind == "set_property":
            self._nodes.setdefault(path, _Node()).properties[data["property"]] = blob

    def commands(self) -> list[bytes]:
        """The scene as msgpack commands, in the order they rebuild it (animation last)."""
        out = []
        for node in self._nodes.values():
            out += [b for b in (node.object, node.transform) if b is not None]
            out += list(node.properties.values())
        if self._animation is not None:
            out.append(self._animation)
        return out

    def get_scene(self) -> str:
        """The scene as one self-contained HTML page."""
        viewer_js = (Path(VIEWER_ROOT) / "main.min.js").read_text(encoding="utf-8")
        encoded = [base64.b64encode(c).decode("ascii") for c in self.commands()]
        return _PAGE.format(
            title=self.title,
            viewer_js=viewer_js.replace("</script>", "<\\/script>"),
            commands=json.dumps(encoded),
        )
