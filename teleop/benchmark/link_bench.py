"""What the split loop costs: the control step through two sites and a link, against the step.

``teleop bench --link`` (or ``python -m teleop.benchmark.link_bench [--steps N]``) prints,
for the paper's pair at the states of a real run, the median and p99 of the control step
without a link (the baseline), through the two sites over an ideal link (``ideal``: the
split alone) and over a ``[link]`` of 2 x 20 ms under each passivity layer, timed in
alternating blocks so that all see the same load of a shared machine, and their ratios.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from teleop.benchmark.control_step_bench import Timing, paper_pair, step_timer, visited_states
from teleop.configs import PairConfig
from teleop.simulation import Scenario


def split_timer(scenario: Scenario, states):
    """A function timing the split loop's tick (both arms' updates and both sites)."""
    loop = scenario.simulator.controller
    q1, v1, q2, v2, _ = states[0]
    loop.start(q1, v1, q2, v2)
    m, s, dt = scenario.master, scenario.slave, scenario.simulator.control_dt
    clock = time.perf_counter

    def run(indices: range, durations: np.ndarray) -> None:
        for k in indices:
            q1, v1, q2, v2, tau_e = states[k % len(states)]
            start = clock()
            loop.control(m.update(q1, v1), s.update(q2, v2), tau_e, dt)
            durations[k] = clock() - start

    return run


def link_costs(config: PairConfig, steps: int = 5000, delay_ms: float = 20.0) -> dict:
    """Median and p99 [us] of the step and of the split tick per passivity layer, and ratios."""
    base = Scenario.from_config(config)
    states = visited_states(base, min(steps * base.simulator.control_dt, 5.0))
    timers = {"step": step_timer(base, states)}
    ideal = config.with_overrides({"link.delay_ms": 0.0, "link.passivity": "none"})
    timers["ideal"] = split_timer(Scenario.from_config(ideal), states)
    for passivity in ("none", "tdpa", "tank"):
        linked = config.with_overrides({"link.delay_ms": delay_ms, "link.passivity": passivity})
        timers[passivity] = split_timer(Scenario.from_config(linked), states)
    durations = {name: np.empty(steps) for name in timers}
    for first in range(0, steps, 200):
        for name, timer in timers.items():
            timer(range(first, min(first + 200, steps)), durations[name])
    timings = {name: Timing.of(d) for name, d in durations.items()}
    step = timings["step"]
    return {
        name: {"median_us": t.median, "p99_us": t.p99, "median_ratio": t.median / step.median,
               "p99_ratio": t.p99 / step.p99}
        for name, t in timings.items()
    }  # fmt: skip


def link_table(costs: dict) -> str:
    """A plain-text table of :func:`link_costs`, with the layer's cost in % of the step."""
    lines = [f"{'variant':8s} {'median us':>10s} {'p99 us':>10s} {'median x':>9s} {'p99 x':>7s}"
             f" {'layer % of step':>16s}"]  # fmt: skip
    for name, c in costs.items():
        lines.append(f"{name:8s} {c['median_us']:10.1f} {c['p99_us']:10.1f} "
                     f"{c['median_ratio']:9.2f} {c['p99_ratio']:7.2f}"
                     f" {100 * (c['median_ratio'] - 1):15.0f}%")  # fmt: skip
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Print the table of :func:`link_costs` for the paper's pair."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000, help="ticks timed per variant")
    args = parser.parse_args(argv)
    print(link_table(link_costs(paper_pair(), args.steps)))


if __name__ == "__main__":
    main()
