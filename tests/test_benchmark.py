"""`teleop bench`: the figures it reports are there and sane (timings are not asserted)."""

from __future__ import annotations

import json

from teleop.benchmark.control_step_bench import bench_pair, paper_pair


def test_bench_pair_reports_every_figure():
    figures = bench_pair(paper_pair(), steps=300, sim_seconds=0.2, states_seconds=0.3)
    for key in (
        "step_us",
        "baseline_us",
        "ratio",
        "real_time_factor",
        "peak_memory_mb",
        "log_bytes_per_s",
    ):
        assert key in figures
    assert 0 < figures["baseline_us"]["median"] < figures["step_us"]["median"]
    assert figures["step_us"]["median"] <= figures["step_us"]["p99"]
    assert figures["ratio"] > 1 and figures["real_time_factor"] > 0
    assert figures["log_bytes_per_s"] > 1000 * 100  # a row of ~40 numbers per millisecond
    for integrator in ("semi_implicit", "rk4"):
        run = figures["integrators"][integrator]
        assert run["real_time_factor"] > 0 and 0 <= run["balance_residual_rel"] < 2e-3
        assert run["tick_ratio"] > 1  # a tick holds a control step, which holds the baseline


def test_bench_json_is_one_object_with_both_pairs_and_the_scaling(tmp_path):
    import json
    import subprocess
    import sys

    args = ["bench", "--json", "--steps", "200", "--sim-seconds", "0.2"]
    proc = subprocess.run(
        [sys.executable, "-m", "teleop", *args],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    figures = json.loads(proc.stdout)
    assert set(figures["pairs"]) == {"paper", "phantom3_panda"}
    assert set(figures["scaling"]) == {"3", "6", "7"}
    for pair in figures["pairs"].values():
        assert {"median", "p99"} <= set(pair["step_us"]) and "median" in pair["baseline_us"]
        assert pair["ratio"] > 1 and pair["peak_memory_mb"] > 0


def test_link_bench_prints_each_passivity_layer_against_the_step(capsys):
    from teleop.cli.main import main as cli_main

    assert cli_main(["bench", "--link", "--steps", "400", "--json"]) == 0
    costs = json.loads(capsys.readouterr().out)
    assert list(costs) == ["step", "ideal", "none", "tdpa", "tank"]
    assert costs["step"]["median_ratio"] == 1.0
    for c in costs.values():
        assert c["p99_us"] >= c["median_us"] > 0
