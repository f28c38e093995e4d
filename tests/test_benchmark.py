"""`teleop bench`: the figures it reports are there and sane (timings are not asserted)."""

from __future__ import annotations

import json

import numpy as np
import pytest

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
    assert list(costs) == ["step", "ideal", "bare", "none", "tdpa", "tank"]
    assert costs["step"]["median_ratio"] == 1.0
    for c in costs.values():
        assert c["p99_us"] >= c["median_us"] > 0


def test_the_bare_split_gives_the_torques_of_the_split_over_a_lossless_delayed_link():
    from teleop.benchmark.control_step_bench import paper_pair, visited_states
    from teleop.benchmark.link_bench import bare_split
    from teleop.simulation import Scenario

    config = paper_pair().with_overrides({"link.delay_ms": 20.0, "link.passivity": "none"})
    states = visited_states(Scenario.from_config(paper_pair()), 0.3)
    split, bare = Scenario.from_config(config), Scenario.from_config(config)
    q1, v1, q2, v2, _ = states[0]
    for scenario in (split, bare):
        scenario.simulator.controller.start(q1, v1, q2, v2)
    tick = bare_split(bare, q1, 20)
    m, s, dt = split.master, split.slave, split.simulator.control_dt
    moved = 0
    for q1, v1, q2, v2, tau_e in states:
        s1, s2 = m.update(q1, v1), s.update(q2, v2)
        a, b = split.simulator.controller.control(s1, s2, tau_e, dt), tick(s1, s2, tau_e)
        for name in ("tau1", "tau2", "xE"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
        moved += bool(np.any(a.tau1 != 0.0))
    assert moved > 200  # the force came back and the master moved with it


@pytest.mark.parametrize(
    "args, message",
    [
        (["--steps", "0", "--sim-seconds", "0.1"], "--steps 0: give a number of control steps"),
        (["--profile", "paper", "--steps", "-5"], "--steps -5"),
        (["--link", "--steps", "0"], "--steps 0"),
        (["--sim-seconds", "0"], "--sim-seconds 0: give a simulated time > 0"),
        (["--sim-seconds", "nan"], "--sim-seconds nan"),
        (["--mujoco", "--sim-seconds", "-1"], "--sim-seconds -1"),
        (["--sim-seconds", "1e6"], "--sim-seconds 1e+06: give a simulated time > 0 and <= 3600"),
    ],
)
def test_bad_bench_flags_are_one_line_naming_the_flag(args, message, capsys, tmp_path, monkeypatch):
    from cli_helpers import assert_refused

    monkeypatch.chdir(tmp_path)
    err = assert_refused(["bench", *args], capsys, tmp_path, message)
    assert "duration_s" not in err and "paper.toml" not in err
