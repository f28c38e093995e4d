"""The simulator on a generic pair: gravity, a 7-dof slave, rates, the log, stops."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.errors import ConfigError
from teleop.plants.pinocchio_plant import SemiImplicitPlant
from teleop.simulation import RunLog, Scenario, Simulator
from teleop.simulation.summary import energy_figures

PANDA_PAIR = {
    "name": "phantom_panda_xy",
    "mode": "consistent",
    "duration_s": 1.5,
    "task": {"axes": "xy"},
    "mapping": {"anchoring": "absolute"},
    "master": {"urdf": "phantom_omni_2dof", "q0": [0.26, -0.37], "gravity": False},
    "slave": {"urdf": "panda", "frame": "panda_hand_tcp"},
    "shape": {"kp": [200.0, 200.0], "kv": [60.0, 60.0]},
    "null_space": {"gain": 5.0, "damping": 1.0, "tasks": [{"type": "joint_reference"}]},
    "observer": {"kf": [50.0, 40.0], "kl": [2.5, 2.0]},
    "operator": {"origin": "start", "waypoints": [[0.0, 0.0, 0.0], [1.5, 0.02, -0.01]]},
}


@pytest.fixture(scope="module")
def panda_run():
    scenario = Scenario.from_config(PairConfig.from_dict(PANDA_PAIR))
    return scenario, scenario.run()


def test_generic_pair_runs_with_gravity_compensated(panda_run):
    scenario, result = panda_run
    assert scenario.slave.nv == 7 and scenario.slave.has_gravity
    assert result.diverged is None
    err = np.linalg.norm(result.log.block("x1") - result.log.block("x2"), axis=1)
    assert err[-1] < 0.5 * err[0]  # the slave closes in on the master
    assert np.abs(result.log.column("E_pot") - result.log.column("E_pot")[0]).max() > 0


def test_energy_balance_closes_with_gravity(panda_run):
    _, result = panda_run
    assert energy_figures(result.log)["balance_residual_rel"] < 1e-6


def test_physics_rate_must_be_a_multiple_of_the_control_rate():
    raw = dict(PANDA_PAIR, control_rate_hz=300.0, physics_rate_hz=1000.0)
    with pytest.raises(ConfigError, match="multiple of the control rate"):
        Scenario.from_config(PairConfig.from_dict(raw))


def test_log_round_trips_through_csv(panda_run, tmp_path):
    _, result = panda_run
    path = tmp_path / "log.csv"
    result.log.write_csv(path)
    back = RunLog.read_csv(path)
    assert back.columns == result.log.columns
    assert back.layout.position_dim == 2 and back.layout.size("q2") == 7
    np.testing.assert_allclose(back.data, result.log.data, rtol=1e-9, atol=1e-12)


def test_run_near_a_singularity_is_damped_counted_and_goes_on():
    config = PairConfig.load("paper").with_overrides(duration_s=1.0)
    config.data["slave"]["q0"] = [-0.2, 0.02, 0.02]  # slave nearly stretched
    scenario = Scenario.from_config(config)
    result = scenario.run()
    summary = scenario.summary(result)
    assert summary["events"]["damped_ticks"] > 0
    assert result.diverged is None


def test_unknown_integrator_is_refused_with_the_valid_ones(paper_scenario):
    s = paper_scenario
    with pytest.raises(ConfigError, match="integrator 'euler' is not known.*rk4.*semi_implicit"):
        Simulator(s.master, s.slave, s.controller, integrator="euler")


def _reference_summary(log, settling_s, dt):
    """Some figures from the whole table at once with plain numpy (the chunks' reference)."""
    data = log.data
    cols = {c: j for j, c in enumerate(log.columns)}
    xE = data[:, [cols[f"xE_{i}"] for i in range(2)]]
    err = np.linalg.norm(xE, axis=1)
    settled = data[:, cols["t"]] >= settling_s
    e = data[:, cols["E_kin"]] + data[:, cols["E_pot"]]
    works = data[:, [cols["W_ctrl"], cols["W_human"], cols["W_env"]]]
    residual = np.abs(e - e[0] - works.sum(axis=1)).max()
    tau2 = data[:, [cols[f"tau2_{i}"] for i in range(7)]]
    return {
        "rms": np.sqrt(np.mean(err**2)),
        "settled": err[settled].max(),
        "max_tau2": np.abs(tau2).max(),
        "residual_rel": residual / np.abs(np.diff(works, axis=0)).sum(),
        "W_ctrl_max": works[:, 0].max(),
    }


def test_summary_from_small_chunks_equals_the_whole_table_reference(panda_run, monkeypatch):
    scenario, result = panda_run
    chunks = RunLog.chunks
    monkeypatch.setattr(RunLog, "chunks", lambda self, rows=97: chunks(self, 97))
    summary = scenario.summary(result)
    ref = _reference_summary(result.log, scenario.settling_time_s, 1e-3)
    e = summary["coordination_error_m"]
    assert e["rms"] == pytest.approx(ref["rms"], rel=1e-12)
    assert e["settled"] == ref["settled"]
    assert summary["max_abs_tau2_Nm"] == ref["max_tau2"]
    assert summary["energy"]["balance_residual_rel"] == pytest.approx(ref["residual_rel"], rel=1e-9)
    assert summary["energy"]["W_ctrl_max_J"] == ref["W_ctrl_max"]
    assert summary["interrupted"] is False


@pytest.fixture(scope="module")
def paper_scenario():
    return Scenario.from_config(PairConfig.load("paper").with_overrides(duration_s=2.0))


def test_stop_request_ends_the_run_at_the_next_tick_with_its_log(paper_scenario, tmp_path):
    stop = threading.Event()

    def press_at_half_a_second(t, log):
        if t >= 0.5:
            stop.set()

    result = paper_scenario.run(on_tick=press_at_half_a_second, stop=stop, log_folder=tmp_path)
    assert result.interrupted and result.diverged is None
    t = result.log.column("t")
    assert result.log.rows == 501 and t[-1] == pytest.approx(0.5)
    assert np.all(np.isfinite(result.log.data))
    assert result.log.path.parent == tmp_path  # streamed where asked
    summary = paper_scenario.summary(result)
    assert summary["interrupted"] is True and summary["duration_s"] == pytest.approx(0.5)


def test_stop_may_be_a_callable(paper_scenario):
    ticks = []
    result = paper_scenario.run(on_tick=lambda t, log: ticks.append(t), stop=lambda: len(ticks) > 9)
    assert result.interrupted and result.log.rows == 10


def test_divergence_keeps_the_log_up_to_there(paper_scenario):
    sim = paper_scenario.simulator
    limit = sim.energy_limit_J
    sim.energy_limit_J = 1e-6  # [J]: the operator's first motions exceed it
    try:
        result = paper_scenario.run()
    finally:
        sim.energy_limit_J = limit
    assert result.diverged is not None and "kinetic energy" in result.diverged.cause
    assert not result.interrupted
    assert 1 < result.log.rows < 2001
    assert result.log.column("t")[-1] == pytest.approx(result.diverged.time_s)


def test_plants_given_to_the_simulator_replace_the_default_ones(paper_scenario):
    s = paper_scenario
    default = s.simulator
    semi = Simulator(
        s.master,
        s.slave,
        s.controller,
        default.environment,
        default.operator,
        plants=(
            SemiImplicitPlant(s.master, default.master_plant.external),
            SemiImplicitPlant(s.slave, default.slave_plant.external),
        ),
    )
    rk4 = default.run(0.5, s.q1_0, s.q2_0)
    ours = semi.run(0.5, s.q1_0, s.q2_0)
    gap = np.abs(ours.log.block("x2") - rk4.log.block("x2")).max()
    assert 0 < gap < 1e-4  # [m]: another integrator, the same motion
    assert energy_figures(ours.log)["balance_residual_rel"] < 1e-4


def test_joint_limit_excess_counts_the_revolute_joints_of_an_arm_with_continuous_ones(kinova):
    from teleop.simulation.summary import _limit_excess

    limits = kinova.limits
    revolute = int(np.flatnonzero(np.isfinite(limits.angle_lower))[0])
    theta = np.tile(limits.center, (3, 1))  # mid-range, 0 for the continuous joints
    theta[1, revolute] = limits.angle_lower[revolute] - 0.05  # [rad] below its limit
    theta[2, limits.continuous] = 3.0  # continuous joints: anywhere
    assert _limit_excess(theta, limits) == pytest.approx(0.05, rel=1e-9)
    assert _limit_excess(theta[[0, 2]], limits) == 0.0
