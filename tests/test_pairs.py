"""Arbitrary URDF pairs from flags-like configs: defaults that settle without tuning."""

from __future__ import annotations

import numpy as np
import pytest
from pinned.runs import PAIR_DURATION_S as DURATION_S
from pinned.runs import PAIRS, pair_raw

from teleop.configs import PairConfig
from teleop.simulation import Scenario


def pair_config(master, master_frame, slave, slave_frame, task, **top) -> PairConfig:
    return PairConfig.from_dict(pair_raw(master, master_frame, slave, slave_frame, task, **top))


def run(config: PairConfig):
    scenario = Scenario.from_config(config)
    result = scenario.run()
    return scenario, result, scenario.summary(result)


@pytest.fixture(scope="module", params=list(PAIRS))
def pair_run(request, pinned_runs):
    """Each pair with the defaults (shared with ``test_pinned_figures.py``)."""
    return request.param, *pinned_runs.get(request.param)


def test_pair_runs_to_the_end(pair_run):
    _, _, result, summary = pair_run
    assert result.diverged is None
    assert summary["duration_s"] == pytest.approx(DURATION_S)


def test_coordination_settles_under_1mm_and_10mrad(pair_run):
    name, _, _, summary = pair_run
    assert summary["settling_time_s"] == pytest.approx(DURATION_S / 4)
    assert summary["coordination_error_m"]["settled"] < 1e-3
    if name.endswith("pose"):
        assert summary["orientation_error_rad"]["settled"] < 0.01


def test_operator_moves_the_master_a_few_centimetres(pair_run):
    _, scenario, result, _ = pair_run
    k = len(scenario.master.task.position_rows)
    x1 = result.log.block("x1")[:, :k]
    travel = np.linalg.norm(x1 - x1[0], axis=1).max()
    assert 0.01 < travel < 0.1
    x2 = result.log.block("x2")[:, :k]
    assert np.linalg.norm(x2 - x2[0], axis=1).max() > 0.01  # and the slave follows


def test_no_joint_or_effort_limit_is_exceeded(pair_run):
    _, _, _, summary = pair_run
    assert summary["events"]["saturated_ticks"] == 0
    assert summary["events"]["joint_limit_excess_rad"] == 0.0


def test_energy_balance_closes_with_gravity_on(pair_run):
    _, scenario, result, summary = pair_run
    assert scenario.master.has_gravity and scenario.slave.has_gravity
    assert np.ptp(result.log.column("E_pot")) > 0
    assert summary["energy"]["balance_residual_rel"] < 2e-3


def test_square_pair_gives_the_same_run_in_both_modes(pinned_runs):
    """n2 = n1: the Euclidean and inertia-weighted inverses coincide (docs/decomposition.md)."""
    logs = []
    for mode in ("paper", "consistent"):
        _, result, summary = pinned_runs.get(f"omni3_omni3_xyz_{mode}")
        assert (summary["mode"], summary["n1"], summary["n2"]) == (mode, 3, 3)
        assert summary["coordination_error_m"]["settled"] < 1e-3
        logs.append(result.log)
    for group in ("x2", "tau1", "tau2", "W_ctrl"):
        np.testing.assert_allclose(
            logs[0].block(group), logs[1].block(group), rtol=1e-6, atol=1e-9, err_msg=group
        )


def test_clutch_holds_the_slave_and_relatches_without_a_jump():
    config = pair_config("phantom_omni_3dof", None, "panda", None, "xyz", duration_s=4.0)
    config.data["operator"]["clutch"] = [[1.5, 2.5]]
    scenario, result, summary = run(config)
    log = result.log
    t, clutch = log.column("t"), log.column("clutch") > 0
    assert summary["events"]["clutch_s"] == pytest.approx(1.0, abs=2e-3)
    x1, x2, xE = log.block("x1"), log.block("x2"), log.block("xE")
    held = clutch & (t > 1.6)
    assert np.linalg.norm(x1[held] - x1[held][0], axis=1).max() > 5e-3  # master moves
    assert np.linalg.norm(x2[held] - x2[held][0], axis=1).max() < 1e-3  # slave holds
    after = np.flatnonzero(~clutch & (t > 2.5))[0]
    assert np.linalg.norm(xE[after]) < 1e-4  # offset re-latched: no step in the error
    v2 = np.linalg.norm(np.diff(x2, axis=0), axis=1) / np.diff(t)
    assert v2[after - 5 : after + 5].max() < 0.05  # no jump in the slave's motion [m/s]
    assert result.diverged is None


def test_scaled_and_rotated_mapping_moves_the_slave_accordingly():
    config = pair_config(
        "phantom_omni_3dof",
        None,
        "panda",
        None,
        "xyz",
        duration_s=4.0,
        mapping={"scale": 2.0, "rotation_rpy": [0.0, 0.0, np.pi / 2]},
    )
    _, result, summary = run(config)
    assert summary["coordination_error_m"]["settled"] < 1e-3
    x1, x2 = result.log.block("x1"), result.log.block("x2")
    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    expected = (2.0 * (x1 - x1[0])) @ R.T
    np.testing.assert_allclose(x2 - x2[0], expected, atol=1e-3)
    assert np.abs(expected).max() > 0.02
