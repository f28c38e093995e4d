"""`teleop bench --profile`: where the control step's time goes, by function (cProfile)."""

from __future__ import annotations

import cProfile
import io
import pstats

import numpy as np

from teleop.benchmark.control_step_bench import omni3_pair, paper_pair, step_timer, visited_states
from teleop.simulation.scenario import Scenario

PAIRS = {"paper": paper_pair, "phantom3_panda": lambda: omni3_pair("panda")}


def profile_step(pair: str = "paper", steps: int = 5000, rows: int = 20) -> str:
    """CProfile of ``steps`` control steps of ``pair`` at the states of a real run.

    Returns the table of the ``rows`` functions with the most own time (Pinocchio's calls
    count inside the Python function that makes them).
    """
    scenario = Scenario.from_config(PAIRS[pair]())
    states = visited_states(scenario, 2.0)
    step = step_timer(scenario, states)
    step(range(200), np.empty(200))  # warm-up: kernels loaded
    profiler = cProfile.Profile()
    durations = np.empty(steps)
    profiler.enable()
    step(range(steps), durations)
    profiler.disable()
    out = io.StringIO()
    stats = pstats.Stats(profiler, stream=out).strip_dirs().sort_stats("tottime")
    stats.print_stats(rows)
    return f"control step of {pair!r}, {steps} calls under cProfile\n{out.getvalue()}"
