"""`teleop bench`: the control step against the Pinocchio calls it cannot avoid.

For each pair: run a short simulation, take the states it visited, and time on those states

* the control step, ``TeleopController.step`` (kinematics and dynamics update, mapping,
  decomposition, controllers, observer);
* the baseline, the Pinocchio calls that step cannot avoid: for each arm (on its
  :attr:`~teleop.robot.robot_model.RobotModel.dynamics_model`, after the compiled twin map
  ``twin.expand`` for an arm with mimic joints) ``crba`` (M),
  ``computeCoriolisMatrix`` (C, and the joint Jacobians and their time variation),
  ``updateFramePlacement`` (x), ``getFrameJacobian`` (J), ``getFrameJacobianTimeVariation``
  (Jdot);

in alternating blocks of 200 calls, so that both see the same load; then the simulator's
real-time factor at 1 kHz physics and control with logging on, with each integrator
(``real_time_factor`` is the real-time one's, ``semi_implicit``; ``integrators`` gives both,
with the tick's ratio to the baseline and the energy balance each closes to), the peak
resident memory of the process (``ru_maxrss``, so it includes Pinocchio, numpy, numba's
compiler and the models) and the size of the run's log per simulated second. All in one
process, one run.
"""

from __future__ import annotations

import io
import resource
import time
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from teleop.configs.pair_config import PairConfig
from teleop.plants.pinocchio_plant import INTEGRATORS
from teleop.simulation.scenario import Scenario
from teleop.simulation.summary import energy_figures

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_RUN_FIGURES = (
    "real_time_factor",
    "real_time_factor_mean",
    "tick_us",
    "tick_ratio",
    "balance_residual_rel",
)


def paper_pair() -> PairConfig:
    """The paper's config."""
    return PairConfig.load("paper")


def omni3_pair(slave: str = "panda", duration_s: float = 10.0) -> PairConfig:
    """phantom_omni_3dof -> ``slave`` in xyz with the defaults."""
    return PairConfig.from_dict(
        {
            "name": f"phantom3_{slave}",
            "duration_s": duration_s,
            "task": {"axes": "xyz"},
            "master": {"urdf": "phantom_omni_3dof"},
            "slave": {"urdf": slave},
        }
    )


@dataclass(frozen=True)
class Timing:
    """Median and 99th percentile of repeated calls [us]."""

    median: float
    p99: float

    @classmethod
    def of(cls, seconds: np.ndarray) -> Timing:
        """From per-call durations [s]."""
        us = 1e6 * np.asarray(seconds)
        return cls(float(np.median(us)), float(np.percentile(us, 99)))


def visited_states(scenario: Scenario, seconds: float):
    """States (q1, v1, q2, v2, tau_e) of a real run of ``seconds``, one per control tick."""
    sim = scenario.simulator
    result = sim.run(seconds, scenario.q1_0, scenario.q2_0)
    log = result.log
    m, s = scenario.master, scenario.slave
    q1 = [m.configuration(a) if m.nq != m.nv else a for a in log.block("q1")]
    q2 = [s.configuration(a) if s.nq != s.nv else a for a in log.block("q2")]
    return list(zip(q1, log.block("dq1"), q2, log.block("dq2"), log.block("tau_e"), strict=True))


def step_timer(scenario: Scenario, states):
    """A function timing ``TeleopController.step`` at the states of given indices."""
    ctrl = scenario.controller
    q1, v1, q2, v2, _ = states[0]
    ctrl.start(q1, v1, q2, v2)
    dt = scenario.simulator.control_dt
    clock = time.perf_counter

    def run(indices: range, durations: np.ndarray) -> None:
        for k in indices:
            q1, v1, q2, v2, tau_e = states[k % len(states)]
            start = clock()
            ctrl.step(q1, v1, q2, v2, tau_e, dt)
            durations[k] = clock() - start

    return run


def baseline_timer(scenario: Scenario, states):
    """A function timing the unavoidable Pinocchio calls for both arms at the same states."""
    arms = []
    for robot in (scenario.master, scenario.slave):
        model = robot.dynamics_model
        arms.append((model, model.createData(), model.getFrameId(robot.frame), robot.twin))
    clock = time.perf_counter

    def run(indices: range, durations: np.ndarray) -> None:
        for k in indices:
            q1, v1, q2, v2, _ = states[k % len(states)]
            start = clock()
            for (model, data, fid, tw), q, v in zip(arms, (q1, q2), (v1, v2), strict=True):
                if tw is not None:
                    q, v = tw.expand(q, v)  # the same compiled map as Robot.update
                pin.crba(model, data, q)
                pin.computeCoriolisMatrix(model, data, q, v)
                pin.updateFramePlacement(model, data, fid)
                pin.getFrameJacobian(model, data, fid, _LWA)
                pin.getFrameJacobianTimeVariation(model, data, fid, _LWA)
            durations[k] = clock() - start

    return run


def time_step_and_baseline(
    scenario: Scenario, states, steps: int, block: int = 200
) -> tuple[Timing, Timing]:
    """Time the control step and its baseline ``steps`` times each, in alternating blocks.

    Interleaving puts both under the same load of a shared machine, so their ratio holds
    even when the machine's speed drifts during the measurement.
    """
    step, baseline = step_timer(scenario, states), baseline_timer(scenario, states)
    step_s, baseline_s = np.empty(steps), np.empty(steps)
    for first in range(0, steps, block):
        indices = range(first, min(first + block, steps))
        step(indices, step_s)
        baseline(indices, baseline_s)
    return Timing.of(step_s), Timing.of(baseline_s)


def simulate(config: PairConfig, seconds: float, integrator: str) -> dict:
    """Real-time factor and energy balance of a run with ``integrator``; memory and log size.

    Every control tick (the control step, the log row and the physics steps up to the next
    tick) is timed. Returns real_time_factor (control period / median tick time: robust to
    the pauses of a shared machine), real_time_factor_mean (simulated / wall-clock time of
    the whole run), tick_us (median, p99), balance_residual_rel (the run's energy balance
    residual over its total absolute work), peak_memory_mb (process peak RSS) and
    log_bytes_per_s (the CSV log per simulated second).
    """
    config = config.with_overrides(duration_s=seconds, integrator=integrator)
    Scenario.from_config(config.with_overrides(duration_s=0.05)).run()  # kernels loaded
    scenario = Scenario.from_config(config)
    stamps: list[float] = []
    clock = time.perf_counter
    start = clock()
    result = scenario.run(on_tick=lambda t, log: stamps.append(clock()))
    wall = clock() - start
    tick = Timing.of(np.diff(stamps))
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # Linux: kB
    buffer = io.StringIO()
    np.savetxt(buffer, result.log.data, delimiter=",", fmt="%.10g")
    return {
        "real_time_factor": 1e6 * scenario.simulator.control_dt / tick.median,
        "real_time_factor_mean": seconds / wall,
        "tick_us": {"median": tick.median, "p99": tick.p99},
        "balance_residual_rel": energy_figures(result.log)["balance_residual_rel"],
        "peak_memory_mb": peak / 2**20,
        "log_bytes_per_s": len(buffer.getvalue()) / seconds,
    }


def bench_pair(
    config: PairConfig, steps: int = 10_000, sim_seconds: float = 5.0, states_seconds: float = 10.0
) -> dict:
    """Every figure of one pair (see the module docstring).

    Args:
        config: The pair.
        steps: Control steps timed (and as many baseline calls).
        sim_seconds: Simulated time of the real-time-factor run [s].
        states_seconds: Length of the run whose states are replayed [s].
    """
    scenario = Scenario.from_config(config)
    states = visited_states(scenario, min(float(config["duration_s"]), states_seconds))
    step, base = time_step_and_baseline(scenario, states, steps)
    runs = {name: simulate(config, sim_seconds, name) for name in INTEGRATORS}
    for run in runs.values():  # the tick against the same run's baseline: steadier than RTF
        run["tick_ratio"] = run["tick_us"]["median"] / base.median
    fast = runs["semi_implicit"]
    return {
        "n1": scenario.master.nv,
        "n2": scenario.slave.nv,
        "step_us": {"median": step.median, "p99": step.p99},
        "baseline_us": {"median": base.median, "p99": base.p99},
        "ratio": step.median / base.median,
        "real_time_factor": fast["real_time_factor"],
        "peak_memory_mb": max(r["peak_memory_mb"] for r in runs.values()),
        "log_bytes_per_s": fast["log_bytes_per_s"],
        "integrators": {name: {k: r[k] for k in _RUN_FIGURES} for name, r in runs.items()},
    }


def run_benchmark(
    steps: int = 10_000,
    sim_seconds: float = 5.0,
    scaling_slaves: tuple[str, ...] = ("phantom_omni_3dof", "ur5", "panda"),
) -> dict:
    """The whole benchmark: both pairs, then the step cost as the slave grows."""
    pairs = {
        "paper": bench_pair(paper_pair(), steps, sim_seconds),
        "phantom3_panda": bench_pair(omni3_pair("panda"), steps, sim_seconds),
    }
    scaling = {}
    for slave in scaling_slaves:
        scenario = Scenario.from_config(omni3_pair(slave))
        states = visited_states(scenario, 2.0)
        step, base = time_step_and_baseline(scenario, states, max(steps // 5, 1000))
        scaling[str(scenario.slave.nv)] = {
            "slave": slave,
            "step_us": {"median": step.median, "p99": step.p99},
            "baseline_us": {"median": base.median},
            "ratio": step.median / base.median,
        }
    return {"pairs": pairs, "scaling": scaling}
