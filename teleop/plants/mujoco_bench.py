"""`teleop bench --mujoco`: the simulator's tick on the MuJoCo plant against the Pinocchio plant.

Every control tick of a run (control step, log row, the physics up to the next tick) is
timed, as in :func:`teleop.benchmark.control_step_bench.simulate`. The runs, in one process:

* ``paper``: the paper config without its wall, on both plants (no contact);
* ``panda_box``: the shipped Omni -> Panda box push on the Pinocchio plant without the
  objects (the baseline), on MuJoCo without the objects (no contact), and on MuJoCo with
  the table and the box, its ticks split into those with and without a slave contact.

Each figure is the median and p99 tick [us], its ratio to the same config's Pinocchio
tick median in the same run, and the real-time factor (control period / median tick).
"""

from __future__ import annotations

import time

import numpy as np

from teleop.benchmark.control_step_bench import Timing
from teleop.configs.pair_config import PairConfig
from teleop.simulation.scenario import Scenario


def timed_run(config: PairConfig) -> tuple[np.ndarray, np.ndarray]:
    """Tick durations [s] of a run and, per tick, whether the slave touched something."""
    Scenario.from_config(config.with_overrides(duration_s=0.05)).run()  # kernels loaded
    scenario = Scenario.from_config(config)
    stamps: list[float] = []
    result = scenario.run(on_tick=lambda t, log: stamps.append(time.perf_counter()))
    touching = np.linalg.norm(result.log.block("f_e"), axis=1) > 0.0
    return np.diff(stamps), touching[1 : len(stamps)]


def figures(seconds: np.ndarray, baseline_us: float, control_dt: float) -> dict:
    """Median, p99 [us], ratio to the baseline median, real-time factor of tick durations."""
    timing = Timing.of(seconds)
    return {
        "tick_us": {"median": timing.median, "p99": timing.p99},
        "ratio": timing.median / baseline_us,
        "real_time_factor": 1e6 * control_dt / timing.median,
        "ticks": int(len(seconds)),
    }


def mujoco_benchmark(paper_seconds: float = 5.0) -> dict:
    """The figures of the module docstring."""
    out: dict = {}
    paper = PairConfig.load("paper").with_overrides(walls=[], duration_s=paper_seconds)
    dt = 1.0 / float(paper["control_rate_hz"])
    base, _ = timed_run(paper)
    base_us = Timing.of(base).median
    mj, _ = timed_run(paper.with_overrides(plant="mujoco"))
    out["paper"] = {"pinocchio": figures(base, base_us, dt), "mujoco": figures(mj, base_us, dt)}
    box = PairConfig.load("panda_box")
    dt = 1.0 / float(box["control_rate_hz"])
    base, _ = timed_run(box.with_overrides(plant="pinocchio", objects=[]))
    base_us = Timing.of(base).median
    free, _ = timed_run(box.with_overrides(objects=[]))
    ticks, touching = timed_run(box)
    out["panda_box"] = {
        "pinocchio": figures(base, base_us, dt),
        "mujoco_no_objects": figures(free, base_us, dt),
        "mujoco_free_ticks": figures(ticks[~touching], base_us, dt),
        "mujoco_contact_ticks": figures(ticks[touching], base_us, dt),
    }
    return out


def mujoco_table(results: dict) -> str:
    """A plain-text table of :func:`mujoco_benchmark`'s figures."""
    lines = [
        "run        plant / ticks         tick median / p99 [us]  ratio  real-time factor",
        "---------  --------------------  ----------------------  -----  ----------------",
    ]
    for run, rows in results.items():
        for name, row in rows.items():
            tick = row["tick_us"]
            lines.append(
                f"{run:9s}  {name:20s}  {tick['median']:9.1f} / {tick['p99']:9.1f}"
                f"  {row['ratio']:5.2f}  {row['real_time_factor']:16.2f}"
            )
    return "\n".join(lines)
