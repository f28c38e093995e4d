"""Whole runs on the MuJoCo plant: the same as on the Pinocchio plant without contacts; real
contacts with the paper's wall and with a loose box; a payload the controller does not know."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from pinned.runs import pair_raw

from teleop.configs import PairConfig
from teleop.errors import ConfigError
from teleop.simulation import Scenario

#: The pinned summaries of the Pinocchio plant's runs (tests/test_pinned_figures.py keeps them).
PINNED = json.loads((Path(__file__).parent / "pinned" / "figures.json").read_text())["runs"]


def _run(config: PairConfig):
    scenario = Scenario.from_config(config)
    result = scenario.run()
    return result, scenario.summary(result)


@pytest.mark.parametrize(
    "config",
    [
        PairConfig.load("paper").with_overrides(walls=[], duration_s=10.0),
        PairConfig.from_dict(pair_raw("phantom_omni_3dof", None, "panda", None, "xyz")),
    ],
    ids=["paper_no_walls", "omni3_panda"],
)
def test_without_contacts_both_plants_give_the_same_run(config):
    pin_result, _ = _run(config)
    mj_result, mj_summary = _run(config.with_overrides(plant="mujoco"))
    assert pin_result.diverged is None and mj_result.diverged is None
    assert mj_summary["plant"] == "mujoco"
    for name in ("q1", "q2"):
        a, b = pin_result.log.block(name), mj_result.log.block(name)
        assert a.shape == b.shape
        np.testing.assert_allclose(b, a, atol=1e-6, err_msg=name)
    assert np.abs(mj_result.log.block("f_e")).max() == 0.0


def test_paper_run_on_mujoco_touches_the_wall_box_as_long_as_the_spring_wall():
    spring = PINNED["paper_paper"]["summary"]  # the same config on the Pinocchio plant
    _, mj_summary = _run(PairConfig.load("paper").with_overrides(plant="mujoco"))
    assert mj_summary["wall_contact_s"] >= spring["wall_contact_s"] > 5.0
    assert mj_summary["diverged"] is None
    assert mj_summary["coordination_error_m"]["settled"] < 1e-3
    assert mj_summary["energy"]["balance_residual_rel"] < 2e-3


def test_panda_pushes_the_loose_box_across_the_table_and_the_master_feels_it():
    config = PairConfig.load("panda_box").with_overrides(duration_s=6.0)
    scenario = Scenario.from_config(config)
    box = scenario.simulator.slave_plant
    start = box.body_position("box")
    result = scenario.run()
    summary = scenario.summary(result)
    moved = box.body_position("box") - start
    free, _ = _run(config.with_overrides(objects=[]))  # the same hand, nothing to touch
    touching = np.linalg.norm(result.log.block("f_e"), axis=1) > 0.0
    assert result.diverged is None and summary["events"]["saturated_ticks"] == 0
    assert moved[0] > 0.02 and abs(moved[1]) < 0.01  # pushed forward along x
    assert touching.sum() > 1000  # a second or more of contact
    # the master's torque during contact departs from the contact-free run's: it feels the box
    felt = np.abs(result.log.block("tau1") - free.log.block("tau1"))[touching].max()
    assert felt > 0.02  # [N m]
    assert summary["energy"]["balance_residual_rel"] < 2e-3


def test_a_payload_the_controller_does_not_know_leaves_a_steady_error_and_stays_stable():
    raw = pair_raw("phantom_omni_3dof", None, "panda", None, "xyz", duration_s=4.0)
    config = PairConfig.from_dict(raw).with_overrides(plant="mujoco")
    _, matched = _run(config)
    result, loaded = _run(config.with_overrides({"slave.payload_kg": 0.5}))
    assert result.diverged is None and loaded["events"]["saturated_ticks"] == 0
    assert loaded["payload_kg"] == [0.0, 0.5]
    assert loaded["coordination_error_m"]["final"] > 10 * matched["coordination_error_m"]["final"]
    assert loaded["coordination_error_m"]["max"] < 5e-3
    assert loaded["energy"]["balance_residual_rel"] < 1e-6


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        (
            {"objects": [{"type": "sphere", "size": [0.1]}]},
            r"objects needs plant = \"mujoco\"",
        ),
        ({"slave.payload_kg": 0.5}, r"slave\.payload_kg needs plant = \"mujoco\""),
    ],
)
def test_objects_and_payloads_on_the_pinocchio_plant_are_refused_with_the_way_out(changes, message):
    with pytest.raises(ConfigError, match=message):
        PairConfig.load("paper").with_overrides(changes)


def test_a_wall_whose_faces_are_not_orthogonal_cannot_become_a_box():
    faces = [
        {"point": [0.0, 0.0], "normal": [-1.0, 0.0]},
        {"point": [0.0, 0.0], "normal": [-1.0, 1.0]},
    ]
    wall = {"faces": faces, "stiffness": 10.0}
    config = PairConfig.load("paper").with_overrides(plant="mujoco", walls=[wall])
    with pytest.raises(ConfigError, match=r"walls\[0\].*orthogonal"):
        Scenario.from_config(config)
