"""Make the README's viewer picture: python docs/make_screenshot.py (needs Chromium).

Runs phantom_omni_3dof -> panda (xyz, 4 s), writes the run as a self-contained meshcat page,
opens it in headless Chromium, stops the animation at its end and saves the picture as
docs/images/viewer_omni3_panda.png (800 x 600). Rerun it after changing the viewer.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from teleop.configs import PairConfig
from teleop.simulation import Scenario
from teleop.viz.animation import animated_scene
from teleop.viz.browser import HeadlessBrowser

OUT = Path(__file__).resolve().parent / "images" / "viewer_omni3_panda.png"
PAIR = {
    "duration_s": 4.0,
    "task": {"axes": "xyz"},
    "master": {"urdf": "phantom_omni_3dof"},
    "slave": {"urdf": "panda"},
}
AT_END_JS = """viewer.animator.pause(); viewer.animator.seek(viewer.animator.duration);
document.querySelector(".dg.main").style.display = "none"; viewer.set_dirty(); true"""


def main() -> Path:
    """Run, export, photograph; return the PNG's path."""
    scenario = Scenario.from_config(PairConfig.from_dict(PAIR))
    log = scenario.run().log
    with tempfile.TemporaryDirectory() as tmp:
        page = Path(tmp) / "run.html"
        page.write_text(animated_scene(scenario, log).static_html(), encoding="utf-8")
        with HeadlessBrowser(800, 600) as browser:
            browser.open(page.as_uri())
            browser.wait_for("window.teleopCommandsLoaded > 0", 30, "the scene")
            browser.evaluate(AT_END_JS)
            browser.wait_for("true", 1)
            OUT.parent.mkdir(parents=True, exist_ok=True)
            browser.screenshot(OUT)
    print(f"wrote {OUT} ({OUT.stat().st_size / 1e3:.0f} kB)")
    return OUT


if __name__ == "__main__":
    main()
