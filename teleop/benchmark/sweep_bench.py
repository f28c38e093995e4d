"""Sweep throughput on a LocalCluster of 1 and 2 workers, and the cost of one paper point.

The sweep is ``POINTS`` points of the paper config (10 s, the real-time integrator
``semi_implicit``, no log; the axis ``null_space.gain`` barely changes the cost of a point).
For each worker count a LocalCluster is started and warmed first (every worker imports teleop
and loads the kernels from numba's cache), so the figures are those of the sweep proper:

* points per minute and simulated seconds per wall-clock second, from the first submission
  to the last result (the rounds alternate 1, 2, 1, 2 workers; the median of the rounds);
* the speed-up of 2 workers over 1 (target >= 1.7 on two free cores), and the concurrency
  (the points' simulator times summed over the wall-clock time: how many ran at once; near 2
  with a low speed-up means the cores were busy with something else);
* the cost of one point in the sweep with 1 worker: wall-clock time per point, all included
  (build, run, write, Dask), as a ratio to the baseline: the same point run in this process
  (``Scenario.from_config(config).run()``, median of ``BASELINE_RUNS``); and the median and p99
  of the simulator's own time per point (``wall_clock_s`` of the table), as ratios to it.

Run: ``python -m teleop.benchmark.sweep_bench`` (``--points N``, ``--rounds R``, ``--json``).
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from teleop.configs.pair_config import PairConfig
from teleop.simulation.scenario import Scenario
from teleop.sweep.plan import plan
from teleop.sweep.runner import dask_client, run_sweep, warm_up
from teleop.sweep.spec import SweepSpec

POINTS = 8
BASELINE_RUNS = 3
DURATION_S = 10.0


def bench_spec(points: int = POINTS, duration_s: float = DURATION_S) -> SweepSpec:
    """``points`` paper points of ``duration_s`` [s] over ``null_space.gain``."""
    gains = [float(g) for g in np.linspace(1.0, 3.0, points)]
    raw = {
        "name": "bench",
        "base": "paper",
        "duration_s": duration_s,
        "integrator": "semi_implicit",
        "axes": {"null_space.gain": gains},
    }
    return SweepSpec.from_dict(raw)


def _warm_worker(data: dict) -> bool:
    """Import teleop and load the kernels on a worker (two control ticks of the point)."""
    from teleop.sweep.plan import Point

    config = PairConfig.from_dict(data)
    warm_up(Point(0, "warm", {}, config))
    return True


def sweep_round(spec: SweepSpec, workers: int) -> dict:
    """One timed sweep on a fresh, warmed LocalCluster of ``workers`` processes."""
    points = plan(spec)
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp, dask_client(workers, None) as client:
        started = time.perf_counter()
        client.run(_warm_worker, points[0].config.data)
        warm = time.perf_counter()
        report = run_sweep(spec, points, Path(tmp) / "sweep", client, logs=False, progress=False)
    simulated = sum(r["simulated_s"] for r in report.rows)
    return {
        "workers": workers,
        "cluster_start_s": started - start,
        "worker_warm_s": warm - started,  # import teleop, kernels from numba's cache
        "points": len(points),
        "wall_s": report.wall_clock_s,
        "points_per_min": 60.0 * len(points) / report.wall_clock_s,
        "sim_s_per_wall_s": simulated / report.wall_clock_s,
        "run_s": [r["wall_clock_s"] for r in report.rows],
        # points running at once: near the worker count when Dask keeps every worker busy
        "concurrency": sum(r["wall_clock_s"] for r in report.rows) / report.wall_clock_s,
        "statuses": sorted({r["status"] for r in report.rows}),
    }


def baseline_s(spec: SweepSpec) -> float:
    """Median time [s] of the first point run in this process (built and run)."""
    config = plan(spec)[0].config
    times = []
    for _ in range(BASELINE_RUNS):
        start = time.perf_counter()
        Scenario.from_config(config).run()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def sweep_figures(points: int = POINTS, rounds: int = 2) -> dict:
    """Throughput for 1 and 2 workers (median over rounds) and the point cost ratios."""
    started = time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime())
    spec = bench_spec(points)
    warm_up(plan(spec)[0])
    base = baseline_s(spec)
    runs = {1: [], 2: []}
    for _ in range(rounds):
        for workers in (1, 2):
            runs[workers].append(sweep_round(spec, workers))
    one, two = (statistics.median(r["points_per_min"] for r in runs[w]) for w in (1, 2))
    run_s = np.array([s for r in runs[1] for s in r["run_s"]])
    per_point = statistics.median(r["wall_s"] / r["points"] for r in runs[1])
    return {
        "started_utc": started,
        "points": points,
        "duration_s": DURATION_S,
        "baseline_s": base,
        "rounds": {str(w): r for w, r in runs.items()},
        "points_per_min": {"1": one, "2": two},
        "sim_s_per_wall_s": {
            str(w): statistics.median(r["sim_s_per_wall_s"] for r in runs[w]) for w in (1, 2)
        },
        "speedup_2_over_1": two / one,
        "point_in_sweep_s": per_point,
        "point_in_sweep_ratio": per_point / base,
        "run_s_median_ratio": float(np.median(run_s)) / base,
        "run_s_p99_ratio": float(np.percentile(run_s, 99)) / base,
    }


def table(f: dict) -> str:
    """A plain-text report of :func:`sweep_figures`."""
    lines = [
        f"sweep of {f['points']} paper points x {f['duration_s']:g} s (semi_implicit, no log), "
        f"started {f['started_utc']} UTC",
        f"baseline: one point in this process {f['baseline_s']:.3f} s",
        "workers  points/min  sim s / wall s  concurrency  rounds [wall s]"
        "  cluster start + warm [s]",
    ]
    for w in ("1", "2"):
        rounds = f["rounds"][w]
        walls = ", ".join(f"{r['wall_s']:.1f}" for r in rounds)
        warm = ", ".join(f"{r['cluster_start_s']:.1f} + {r['worker_warm_s']:.1f}" for r in rounds)
        lines.append(
            f"{w:>7s}  {f['points_per_min'][w]:10.1f}  {f['sim_s_per_wall_s'][w]:14.2f}"
            f"  {statistics.median(r['concurrency'] for r in rounds):11.2f}  {walls:>15s}  {warm}"
        )
    lines += [
        f"speed-up 2 / 1 workers: {f['speedup_2_over_1']:.2f} (target >= 1.7)",
        f"a point in the sweep (1 worker, all included): {f['point_in_sweep_s']:.3f} s "
        f"= {f['point_in_sweep_ratio']:.2f} x baseline (target <= 1 s)",
        f"simulator time per point: median {f['run_s_median_ratio']:.2f} x, "
        f"p99 {f['run_s_p99_ratio']:.2f} x baseline",
    ]
    return "\n".join(lines)


def main() -> None:
    """Print the figures (``--json``: one JSON object)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=POINTS)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    figures = sweep_figures(args.points, args.rounds)
    print(json.dumps(figures, indent=2) if args.json else table(figures))


if __name__ == "__main__":
    main()
