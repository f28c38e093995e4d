"""The viewer as a user sees it: headless Chromium on a live replay and on an exported HTML file.

For the paper pair (cylinders) and phantom_omni_3dof -> panda (10 MB of Collada meshes in the
URDF), each picture must hold pixels of both arms' colours (blue master, orange slave) and be
framed: the arms' bounding box must span most of the picture.
"""

from __future__ import annotations

import os
import queue
import shutil
import signal
import subprocess
import sys
import threading
import time

import matplotlib.image as mpimg
import numpy as np
import pytest
from viz_helpers import written_run

from teleop.viz.browser import BrowserError, HeadlessBrowser, find_chromium

needs_chromium = pytest.mark.skipif(
    find_chromium() is None and not os.environ.get("TELEOP_REQUIRE_BROWSER"),
    reason="Chromium is not installed (apt-get install chromium); .ci/run installs it",
)

PAIRS = {
    "paper": "paper --duration 13".split(),
    "omni3_panda": "--master phantom_omni_3dof --slave panda --task xyz --duration 3".split(),
}
# Shapes meshcat must have built under /meshcat/master and /meshcat/slave before a picture.
SHAPES = {"paper": 3 + 4, "omni3_panda": 3 + 11}
# Trails take the arms' colours; hidden for the pixel counts, which are about the arms.
HIDE_TRAILS_JS = """viewer.scene_tree.find(["meshcat", "trails"]).object.visible = false;
  viewer.set_dirty(); true"""
MESHES_JS = """(() => { let n = 0; for (const arm of ["master", "slave"]) {
  viewer.scene_tree.find(["meshcat", arm]).object.traverse(c => { if (c.isMesh) n++; }); }
  return n; })()"""


def arm_masks(image: np.ndarray) -> dict[str, np.ndarray]:
    """Pixels of the blue master (0x3366CC) and the orange slave (0xE67E22), shaded or not.

    The background is light grey, the grid grey, walls translucent grey: none is coloured. The
    red force bar has no green (orange keeps about half its red as green).
    """
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return {
        "master": (b - r > 0.25) & (b - g > 0.1),
        "slave": (r - b > 0.3) & (g > 0.3 * r) & (g < 0.8 * r),
    }


def check_both_arms_framed(path) -> dict[str, float]:
    """Both arms in the picture, framed: assertions, and the figures they were made on.

    With TELEOP_SCREENSHOTS=DIR the picture is also kept in DIR, to look at.
    """
    if os.environ.get("TELEOP_SCREENSHOTS"):
        shutil.copy(path, os.environ["TELEOP_SCREENSHOTS"])
    image = mpimg.imread(path)[..., :3]
    masks = arm_masks(image)
    figures = {f"{arm}_px": float(m.mean()) for arm, m in masks.items()}
    for arm, fraction in figures.items():
        # 0.1 % of 800 x 600 is 480 px: one of the PHANToM's links beside a Panda that sets
        # the scale (the master covers 0.15-0.16 % there)
        assert fraction > 0.001, f"{path.name}: too few {arm} pixels ({fraction:.4%})"
    rows, cols = np.nonzero(masks["master"] | masks["slave"])
    figures["width"] = (cols.max() - cols.min() + 1) / image.shape[1]
    figures["height"] = (rows.max() - rows.min() + 1) / image.shape[0]
    # Framed: the two arms span at least 60 % of the picture's width or height. The camera
    # fits the run's postures edge to edge (8 % margin): 74-85 % measured; thin arms cover few
    # pixels (paper: 0.5 % each), so the span, not the area, measures the framing.
    assert max(figures["width"], figures["height"]) > 0.6, f"{path.name}: {figures}"
    return figures


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The two pairs run as `teleop run` runs them."""
    return {name: written_run(tmp_path_factory, name, *args) for name, args in PAIRS.items()}


@pytest.fixture(scope="module")
def browser():
    assert find_chromium() is not None, "TELEOP_REQUIRE_BROWSER is set but Chromium is missing"
    with HeadlessBrowser(800, 600) as b:
        yield b


REPLAY_START_S = 120.0  # bound on a held replay's start and play at --speed 20 [s]


class HeldReplay:
    """``teleop replay --hold`` in its own process group; its output read by threads.

    A reader thread per pipe, so a wait for a line is bounded (a replay that hangs without
    printing cannot block the test) and neither pipe fills up.
    """

    def __init__(self, run_dir):
        cmd = [sys.executable, "-m", "teleop", "replay", str(run_dir), "--speed", "20", "--hold"]
        self.proc = subprocess.Popen(
            cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True
        )
        self.lines: queue.Queue[str | None] = queue.Queue()
        self.stderr: list[str] = []
        self._readers = [
            threading.Thread(target=t, daemon=True) for t in (self._read_out, self._read_err)
        ]
        for reader in self._readers:
            reader.start()

    def _read_out(self) -> None:
        for line in self.proc.stdout:
            self.lines.put(line)
        self.lines.put(None)  # end of output: the replay exited

    def _read_err(self) -> None:
        self.stderr.extend(self.proc.stderr)

    def wait_held(self, timeout_s: float = REPLAY_START_S) -> str:
        """Wait (bounded) until the replay has played and holds; its viewer URL."""
        url, deadline = None, time.monotonic() + timeout_s
        while (left := deadline - time.monotonic()) > 0:
            try:
                line = self.lines.get(timeout=left)
            except queue.Empty:
                break
            if line is None:
                self.stop()
                pytest.fail(f"teleop replay exited: {''.join(self.stderr)}")
            if line.startswith("viewer: "):
                url = line.split(" ", 1)[1].strip()
            if line.startswith("holding the viewer open"):
                return url
        self.stop()
        pytest.fail(f"teleop replay did not finish playing within {timeout_s:g} s")

    def stop(self) -> None:
        """SIGTERM to its process group, SIGKILL if it is still there after 30 s."""
        self._signal(signal.SIGTERM)
        try:
            self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self._signal(signal.SIGKILL)
            self.proc.wait(timeout=30)
        for reader in self._readers:
            reader.join(timeout=5)

    def _signal(self, sig: int) -> None:
        """Send sig to the replay's process group (its own session), if any is left."""
        try:
            os.killpg(self.proc.pid, sig)
        except ProcessLookupError:
            pass


@needs_chromium
@pytest.mark.parametrize("pair", list(PAIRS))
def test_live_replay_shows_both_arms(pair, runs, browser, tmp_path):
    replay = HeldReplay(runs[pair])
    try:
        url = replay.wait_held()
        browser.open(url)
        browser.wait_for(f"{MESHES_JS} >= {SHAPES[pair]}", timeout_s=60, what="the arms' meshes")
        browser.evaluate(HIDE_TRAILS_JS)
        time.sleep(0.5)  # a few frames drawn after the last mesh arrived
        shot = browser.screenshot(tmp_path / f"live_{pair}.png")
    finally:
        replay.stop()
    check_both_arms_framed(shot)


@needs_chromium
@pytest.mark.parametrize("pair", list(PAIRS))
def test_exported_html_opened_from_disk_shows_both_arms(pair, runs, browser, tmp_path):
    page = tmp_path / f"{pair}.html"
    proc = subprocess.run(
        [sys.executable, "-m", "teleop", "replay", str(runs[pair]), "--html", str(page)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    browser.open(page.as_uri())
    browser.wait_for(f"window.teleopCommandsLoaded > 0 && {MESHES_JS} >= {SHAPES[pair]}", 30)
    assert browser.evaluate("viewer.animator.actions.length") > SHAPES[pair]  # animated
    duration = browser.evaluate("viewer.animator.duration")
    assert duration > 2.0  # the whole run, in seconds of animation
    browser.evaluate(HIDE_TRAILS_JS)
    time.sleep(0.3)
    check_both_arms_framed(browser.screenshot(tmp_path / f"html_{pair}.png"))


def test_a_missing_browser_is_named_with_the_way_out(tmp_path):
    with pytest.raises(BrowserError, match="no Chromium at .*apt-get install chromium"):
        HeadlessBrowser(executable=str(tmp_path / "no-such-chromium"))


@needs_chromium
def test_browser_waits_in_real_time_and_reports_a_page_that_never_gets_ready(browser, tmp_path):
    page = tmp_path / "late.html"
    page.write_text("<script>go = () => setTimeout(() => { window.ready = 42; }, 800)</script>")
    browser.open(page.as_uri())
    start = time.monotonic()
    browser.evaluate("go(), true")
    browser.wait_for("window.ready === 42", timeout_s=10)
    assert time.monotonic() - start > 0.7  # it waited for the page's timer, in real time
    with pytest.raises(BrowserError, match="not ready after 0.5 s: never"):
        browser.wait_for("window.never", timeout_s=0.5, what="never")
