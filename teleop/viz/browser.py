"""`HeadlessBrowser`: headless Chromium over the DevTools protocol, to look at a viewer.

Chromium's one-shot ``--screenshot`` mode takes its picture when a *virtual* time budget runs
out, and virtual time does not wait for websocket traffic: a live meshcat viewer whose meshes
are still streaming in is photographed empty. This driver waits in real time for a condition
evaluated in the page (e.g. "meshcat has drawn N meshes"), then captures the picture.

Everything stays on the loopback interface; the browser runs in a fresh profile folder and is
stopped by its PID (see :meth:`HeadlessBrowser.close`).
"""

from __future__ import annotations

import asyncio
import base64
import itertools
import json
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

from tornado.websocket import websocket_connect

from teleop.errors import TeleopError

CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
    "--remote-debugging-address=127.0.0.1",
    "--remote-debugging-port=0",
)


class BrowserError(TeleopError):
    """Chromium is missing, did not start, or a page did not get ready in time."""


def find_chromium() -> str | None:
    """Path of a Chromium executable on PATH, or None."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


class HeadlessBrowser:
    """One headless Chromium with one page, driven over the DevTools protocol.

    Args:
        width, height: Size of the page's viewport [px].
        executable: Chromium binary (default: ``chromium`` on PATH).
        start_timeout_s: How long to wait for the browser to listen [s].
    """

    def __init__(
        self,
        width: int = 800,
        height: int = 600,
        executable: str | None = None,
        start_timeout_s: float = 30.0,
    ):
        exe = shutil.which(executable) if executable else find_chromium()
        if exe is None:
            raise BrowserError(
                f"no Chromium at {executable!r}: install it (apt-get install chromium) or "
                "give the path of a Chromium executable"
                if executable
                else "Chromium is not installed: apt-get install chromium"
            )
        self._profile = Path(tempfile.mkdtemp(prefix="teleop-chromium-"))
        self._proc = subprocess.Popen(
            [exe, *CHROMIUM_FLAGS, f"--user-data-dir={self._profile}", "about:blank"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        self._loop = asyncio.new_event_loop()
        self._ids = itertools.count(1)
        try:
            port = self._wait_for_port(start_timeout_s)
            self._ws = self._run(_connect(_page_socket(port)))
            self._call(
                "Emulation.setDeviceMetricsOverride",
                width=width,
                height=height,
                deviceScaleFactor=1,
                mobile=False,
            )
        except BaseException:
            self.close()
            raise

    def _wait_for_port(self, timeout_s: float) -> int:
        marker = self._profile / "DevToolsActivePort"
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if marker.is_file() and marker.read_text().strip():
                return int(marker.read_text().split()[0])
            if self._proc.poll() is not None:
                raise BrowserError(f"Chromium exited at start with code {self._proc.returncode}")
            time.sleep(0.05)
        raise BrowserError(f"Chromium did not open its DevTools port within {timeout_s} s")

    def _run(self, coro):
        return self._loop.run_until_complete(asyncio.wait_for(coro, 120.0))

    def _call(self, method: str, **params):
        """Send one DevTools command and return its result (events in between are skipped)."""
        return self._run(self._call_async(method, params))

    async def _call_async(self, method: str, params: dict):
        ident = next(self._ids)
        await self._ws.write_message(json.dumps({"id": ident, "method": method, "params": params}))
        while True:
            raw = await self._ws.read_message()
            if raw is None:
                raise BrowserError(f"Chromium closed the DevTools connection during {method}")
            reply = json.loads(raw)
            if reply.get("id") == ident:
                if "error" in reply:
                    raise BrowserError(f"{method} failed: {reply['error'].get('message')}")
                return reply.get("result", {})

    def open(self, url: str) -> None:
        """Navigate the page to ``url`` (http:// or file://) and wait for its load event."""
        self._call("Page.navigate", url=url)
        self.wait_for("document.readyState === 'complete'", timeout_s=60.0, what=f"load {url}")

    def evaluate(self, expression: str):
        """The value of a JavaScript expression in the page (JSON-serialisable)."""
        result = self._call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in result:
            return None
        return result["result"].get("value")

    def wait_for(self, expression: str, timeout_s: float = 60.0, what: str = "") -> None:
        """Poll a JavaScript expression every 0.1 s until it is truthy, at most ``timeout_s``."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.evaluate(expression):
                return
            time.sleep(0.1)
        raise BrowserError(f"page not ready after {timeout_s} s: {what or expression}")

    def screenshot(self, path: str | Path) -> Path:
        """Write the page's viewport as a PNG file and return its path."""
        data = self._call("Page.captureScreenshot", format="png")["data"]
        path = Path(path)
        path.write_bytes(base64.b64decode(data))
        return path

    def close(self) -> None:
        """Stop the browser (by its PID) and remove its profile folder."""
        ws = getattr(self, "_ws", None)
        if ws is not None:
            ws.close()
        if self._proc.poll() is None:
            self._proc.terminate()
            try:
                self._proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait(timeout=10)
        self._loop.close()
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self) -> HeadlessBrowser:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


async def _connect(url: str):
    """Open the DevTools websocket (inside the running loop, as tornado requires)."""
    return await websocket_connect(url, max_message_size=1 << 28)


def _page_socket(port: int) -> str:
    """The DevTools websocket URL of the browser's first page."""
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as reply:
        targets = json.load(reply)
    pages = [t for t in targets if t.get("type") == "page"]
    if not pages:
        raise BrowserError("Chromium opened no page")
    return pages[0]["webSocketDebuggerUrl"]
