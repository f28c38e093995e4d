"""What the split loop costs: the control step through two sites and a link, against the step.

``teleop bench --link`` (or ``python -m teleop.benchmark.link_bench [--steps N]``) prints,
for the paper's pair at the states of a real run, the median and p99 of the control step
without a link (the baseline), through the two sites over an ideal link (``ideal``: the
split alone) and over a ``[link]`` of 2 x 20 ms under each passivity layer, and ``bare``: the
least a split tick in Python can do around the same controller (:func:`bare_timer`). All are
timed in alternating blocks of ``BLOCK`` ticks, so that all see the same load of a shared
machine; a ratio is the median over the blocks of a block's median against the step's in
the same round, which a burst of load on the machine moves by a few tenths of a percent
where the ratio of the overall medians moves by several percent.
"""

from __future__ import annotations

import argparse
import time
from collections import deque

import numpy as np

from teleop.benchmark.control_step_bench import Timing, paper_pair, step_timer, visited_states
from teleop.configs import PairConfig
from teleop.jit.site_kernel import applied_torque, task_force
from teleop.robot.task_space import task_error
from teleop.simulation import Scenario

BLOCK = 100  # ticks per timed block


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


def bare_split(scenario: Scenario, q1: np.ndarray, delay_ticks: int):
    """The bare split's tick ``(s1, s2, tau_e) -> ControlOutput``: what any split tick must do.

    The master's observer and its state sent, a fixed delay of ``delay_ticks`` in each
    direction (a queue), the slave site's controller on the delayed state, the task-force
    solve, J1^T f1 at the master and the true coordination error: no passivity layer, no
    packets, counters, books or site rates. Its torques are those of the split over a
    lossless link of that delay with ``passivity = "none"`` (tested); it is a reference for
    the split's own cost, and no run uses it. Call the scenario's split loop's ``start``
    first (at q1 [rad]: until the first state arrives, the master is at rest there).
    """
    loop = scenario.simulator.controller
    controller, observer = loop.slave_site.controller, loop.master_site.observer
    m, dt = scenario.master, scenario.simulator.control_dt
    start = (m.update(q1, np.zeros(m.nv)), np.zeros(m.nv))
    states, forces = deque([start] * delay_ticks), deque([np.zeros(m.task_dim)] * delay_ticks)
    limit, no_force = np.full(m.nv, np.inf), np.zeros(m.task_dim)

    def tick(s1, s2, tau_e):
        states.append((s1, observer.update(s1, dt)))
        r1, tau_h = states.popleft()
        out = controller.control(r1, s2, tau_e, dt, tau_h)
        f1 = np.empty(m.task_dim)
        task_force(r1.J, out.tau1, r1.g, no_force, r1.xdot, f1)  # (its power unused)
        forces.append(f1)
        tau1 = np.empty(m.nv)
        saturated, _ = applied_torque(s1.J, forces.popleft(), s1.g, limit, s1.xdot, tau1)
        observer.commit(tau1)
        s1m = controller.mapping.apply(s1)
        xE = task_error(s1m.x, s1m.R, s2.x, s2.R)
        return out.with_master_side(tau1, s1, xE, saturated)

    return tick


def bare_timer(scenario: Scenario, states, delay_ticks: int):
    """A function timing :func:`bare_split` from the scenario's start (its arms' updates too)."""
    loop = scenario.simulator.controller
    q1, v1, q2, v2, _ = states[0]
    loop.start(q1, v1, q2, v2)
    tick = bare_split(scenario, q1, delay_ticks)
    m, s = scenario.master, scenario.slave
    clock = time.perf_counter

    def run(indices: range, durations: np.ndarray) -> None:
        for k in indices:
            q1, v1, q2, v2, tau_e = states[k % len(states)]
            start = clock()
            tick(m.update(q1, v1), s.update(q2, v2), tau_e)
            durations[k] = clock() - start

    return run


def link_costs(config: PairConfig, steps: int = 5000, delay_ms: float = 20.0) -> dict:
    """Median and p99 [us] of the step and of each split tick, and their ratios to the step.

    ``median_ratio``: the median over the rounds of alternating blocks of a variant's block
    median over the step's block median of the same round; ``p99_ratio``: of the p99s over
    all ticks.
    """
    base = Scenario.from_config(config)
    states = visited_states(base, min(steps * base.simulator.control_dt, 5.0))
    timers = {"step": step_timer(base, states)}
    ideal = config.with_overrides({"link.delay_ms": 0.0, "link.passivity": "none"})
    timers["ideal"] = split_timer(Scenario.from_config(ideal), states)
    delayed = {"link.delay_ms": delay_ms, "link.passivity": "none"}
    linked = Scenario.from_config(config.with_overrides(delayed))
    ticks = round(delay_ms * 1e-3 / linked.simulator.control_dt)
    timers["bare"] = bare_timer(linked, states, ticks)
    for passivity in ("none", "tdpa", "tank"):
        linked = config.with_overrides({**delayed, "link.passivity": passivity})
        timers[passivity] = split_timer(Scenario.from_config(linked), states)
    steps = max(BLOCK, steps - steps % BLOCK)
    durations = {name: np.empty(steps) for name in timers}
    for first in range(0, steps, BLOCK):
        for name, timer in timers.items():
            timer(range(first, first + BLOCK), durations[name])
    blocks = {name: np.median(d.reshape(-1, BLOCK), axis=1) for name, d in durations.items()}
    step = Timing.of(durations["step"])
    costs = {}
    for name, d in durations.items():
        t = Timing.of(d)
        ratio = float(np.median(blocks[name] / blocks["step"]))
        costs[name] = {"median_us": t.median, "p99_us": t.p99, "median_ratio": ratio,
                       "p99_ratio": t.p99 / step.p99}  # fmt: skip
    return costs


def link_table(costs: dict) -> str:
    """A plain-text table of :func:`link_costs`: each variant's cost in % of the step.

    ``over step``: the whole split tick beyond the step; ``over ideal``: beyond the split over
    an ideal link (what the delayed link and the layer add).
    """
    ideal = costs["ideal"]["median_ratio"] if "ideal" in costs else 1.0
    lines = [f"{'variant':8s} {'median us':>10s} {'p99 us':>10s} {'median x':>9s} {'p99 x':>7s}"
             f" {'% over step':>12s} {'% over ideal':>13s}"]  # fmt: skip
    for name, c in costs.items():
        r = c["median_ratio"]
        over_ideal = f"{100 * (r - ideal):12.1f}%" if name in ("none", "tdpa", "tank") else ""
        lines.append(f"{name:8s} {c['median_us']:10.1f} {c['p99_us']:10.1f} {r:9.3f} "
                     f"{c['p99_ratio']:7.2f} {100 * (r - 1):11.1f}% {over_ideal:>13s}")  # fmt: skip
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Print the table of :func:`link_costs` for the paper's pair."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=10000, help="ticks timed per variant")
    args = parser.parse_args(argv)
    print(link_table(link_costs(paper_pair(), args.steps)))


if __name__ == "__main__":
    main()
