"""Whole runs on the MuJoCo plant: the same as on the Pinocchio plant without contacts."""

from __future__ import annotations

import numpy as np
import pytest
from pinned.runs import pair_raw

from teleop.configs import PairConfig
from teleop.environment import Wall
from teleop.plants.mujoco_pair import mujoco_plants
from teleop.simulation import Scenario
from teleop.simulation.simulator import Simulator


def _on_mujoco(scenario: Scenario) -> Scenario:
    """The scenario with both arms on MuJoCo plants (walls as boxes)."""
    c, old = scenario.config.model, scenario.simulator
    walls = [Wall([(f.point, f.normal) for f in w.faces], w.stiffness, w.damping) for w in c.walls]
    plants = mujoco_plants(
        scenario.master,
        scenario.slave,
        old.operator,
        timestep_s=old.physics_dt,
        integrator=c.integrator,
        walls=walls,
    )
    scenario.simulator = Simulator(
        scenario.master,
        scenario.slave,
        scenario.controller,
        None,
        old.operator,
        control_rate_hz=c.control_rate_hz,
        physics_rate_hz=c.physics_rate_hz,
        use_true_human_torque=not c.observer.enabled,
        energy_limit_J=c.energy_limit_J,
        plants=plants,
    )
    return scenario


def _both(config: PairConfig):
    pin_run = Scenario.from_config(config)
    mj_run = _on_mujoco(Scenario.from_config(config))
    return pin_run.run(), mj_run.run()


@pytest.mark.parametrize(
    "config",
    [
        PairConfig.load("paper").with_overrides(walls=[], duration_s=10.0),
        PairConfig.from_dict(pair_raw("phantom_omni_3dof", None, "panda", None, "xyz")),
    ],
    ids=["paper_no_walls", "omni3_panda"],
)
def test_without_contacts_both_plants_give_the_same_run(config):
    pin_result, mj_result = _both(config)
    assert pin_result.diverged is None and mj_result.diverged is None
    for name in ("q1", "q2"):
        a, b = pin_result.log.block(name), mj_result.log.block(name)
        assert a.shape == b.shape
        np.testing.assert_allclose(b, a, atol=1e-6, err_msg=name)
    assert np.abs(mj_result.log.block("f_e")).max() == 0.0


def test_paper_run_on_mujoco_touches_the_wall_box_as_long_as_the_spring_wall(pinned_runs):
    _, _, pin_summary = pinned_runs.get("paper_paper")  # the same config on the Pinocchio plant
    mj_scenario = _on_mujoco(Scenario.from_config(PairConfig.load("paper")))
    mj_summary = mj_scenario.summary(mj_scenario.run())
    assert mj_summary["diverged"] is None
    assert mj_summary["wall_contact_s"] >= pin_summary["wall_contact_s"]
    assert mj_summary["coordination_error_m"]["settled"] < 1e-3
    assert mj_summary["energy"]["balance_residual_rel"] < 2e-3
