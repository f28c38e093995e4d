"""The simulator on a generic pair: gravity, a 7-dof slave, rates, the log."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.errors import ConfigError
from teleop.simulation import RunLog, Scenario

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
    from teleop.simulation.summary import energy_figures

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
    np.testing.assert_allclose(back.data, result.log.data, rtol=1e-9, atol=1e-12)


def test_run_near_a_singularity_is_damped_counted_and_goes_on():
    config = PairConfig.load("paper").with_overrides(duration_s=1.0)
    config.data["slave"]["q0"] = [-0.2, 0.02, 0.02]  # slave nearly stretched
    scenario = Scenario.from_config(config)
    result = scenario.run()
    summary = scenario.summary(result)
    assert summary["events"]["damped_ticks"] > 0
    assert result.diverged is None


def test_unknown_integrator_is_refused_with_the_valid_ones():
    raw = dict(PANDA_PAIR, integrator="euler")
    with pytest.raises(ConfigError, match="integrator 'euler' is not known.*rk4.*semi_implicit"):
        Scenario.from_config(PairConfig.from_dict(raw))
