"""The runs whose summary figures are pinned, as data, and how to build their configs.

Used both by ``make_pinned.py`` (which computes the figures, normally from the original code)
and by the tests (``tests/conftest.py`` runs each config once per session). Only the public
config API is used, so the same specs build the same runs before and after a refactor.
"""

from __future__ import annotations

import copy
from typing import Any

PAIR_DURATION_S = 6.0
"""Simulated time [s] of each pair run."""


def pair_raw(master, master_frame, slave, slave_frame, task, **top) -> dict[str, Any]:
    """A pair config as a raw dict: the defaults, like ``teleop run --master M --slave S``."""
    return {
        "name": "pair",
        "duration_s": PAIR_DURATION_S,
        "task": {"axes": task},
        "master": {"urdf": master, "frame": master_frame},
        "slave": {"urdf": slave, "frame": slave_frame},
        **top,
    }


PAIRS = {
    "omni3_panda_xyz": ("phantom_omni_3dof", None, "panda", None, "xyz"),
    "omni3_ur5_xyz": ("phantom_omni_3dof", None, "ur5", None, "xyz"),
    "omni3_kinova_xyz": ("phantom_omni_3dof", None, "kinova", "j2s6s200_end_effector", "xyz"),
    "ur5_panda_pose": ("ur5", None, "panda", None, "pose"),
}
"""The spatial pairs of ``tests/test_pairs.py``: master, its frame, slave, its frame, task."""

SQUARE_PAIR = ("phantom_omni_3dof", None, "phantom_omni_3dof", None, "xyz")
"""The square pair (n1 = n2), run for 3 s in both modes."""

RUNS: dict[str, dict[str, Any]] = {
    "paper_paper": {"shipped": "paper", "overrides": {"mode": "paper"}},
    "paper_consistent": {"shipped": "paper", "overrides": {"mode": "consistent"}},
    **{name: {"raw": pair_raw(*spec)} for name, spec in PAIRS.items()},
    **{
        f"omni3_omni3_xyz_{mode}": {"raw": pair_raw(*SQUARE_PAIR, mode=mode, duration_s=3.0)}
        for mode in ("paper", "consistent")
    },
}
"""Run name -> how its config is made: a shipped config with overrides, or a raw dict."""


def build_config(spec: dict[str, Any]):
    """The :class:`~teleop.configs.PairConfig` of one entry of :data:`RUNS`."""
    from teleop.configs import PairConfig

    if "shipped" in spec:
        return PairConfig.load(spec["shipped"]).with_overrides(**spec.get("overrides", {}))
    return PairConfig.from_dict(copy.deepcopy(spec["raw"]))


def run(spec: dict[str, Any]):
    """Build and run one spec: ``(scenario, result, summary)``."""
    from teleop.simulation import Scenario

    scenario = Scenario.from_config(build_config(spec))
    result = scenario.run()
    return scenario, result, scenario.summary(result)
