"""The controller's energy books by term: exact sampled works that add up to W_ctrl."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.control.energy_terms import COLUMNS, TERMS, EnergyLedger
from teleop.simulation import Scenario


def test_ledger_books_the_held_torque_times_the_displacement():
    ledger = EnergyLedger(1, 2)
    ledger.start(np.array([0.0]), np.array([1.0, 2.0]))
    terms = ledger.new_terms()
    terms[0] = [1.0, 2.0, 3.0]
    terms[5] = [0.0, -1.0, 0.5]
    ledger.hold(terms)
    interval = ledger.advance(np.array([0.1]), np.array([1.2, 1.9]))
    assert interval[0] == pytest.approx(0.1 + 0.4 - 0.3)
    assert interval[5] == pytest.approx(-0.2 - 0.05)
    ledger.advance(np.array([0.2]), np.array([1.2, 1.9]))  # the same torques held again
    assert ledger.works[0] == pytest.approx(0.2 + 0.1)
    assert ledger.by_term()[TERMS[5]] == pytest.approx(-0.25)


def test_ledger_wraps_a_continuous_joint_crossing_pi():
    ledger = EnergyLedger(1, 0, wrap=True)
    ledger.start(np.array([np.pi - 0.01]), np.zeros(0))
    terms = ledger.new_terms()
    terms[0] = [2.0]
    ledger.hold(terms)
    ledger.advance(np.array([-np.pi + 0.01]), np.zeros(0))  # moved +0.02 rad across the cut
    assert ledger.works[0] == pytest.approx(0.04)


def _run(mode: str, integrator: str, duration_s: float = 4.0):
    config = PairConfig.load("paper").with_overrides(
        mode=mode, duration_s=duration_s, integrator=integrator
    )
    scenario = Scenario.from_config(config)
    result = scenario.run()
    return scenario, result, scenario.summary(result)


@pytest.mark.parametrize("mode", ["paper", "consistent"])
def test_terms_add_up_to_w_ctrl_exactly_under_rk4(mode):
    # RK4 integrates tau^T v under a held torque as tau^T (q(k+1) - q(k)): the books agree
    # to rounding, so every term's work is the controller's, none is missing.
    _, result, summary = _run(mode, "rk4")
    log = result.log
    total = sum(log.column(c) for c in COLUMNS)
    w_ctrl = log.column("W_ctrl")
    assert np.abs(total - w_ctrl).max() <= 1e-12 * summary["energy"]["total_abs_work_J"]
    assert summary["energy"]["by_term_gap_J"] == pytest.approx(0.0, abs=1e-14)
    assert abs(summary["energy"]["by_term"]["null_gradient_J"]) > 1e-4  # terms are not empty


def test_terms_add_up_to_w_ctrl_to_the_first_order_of_semi_implicit():
    gaps = []
    for rate in (1000.0, 2000.0):
        config = PairConfig.load("paper").with_overrides(
            duration_s=4.0, integrator="semi_implicit", control_rate_hz=rate, physics_rate_hz=rate
        )
        scenario = Scenario.from_config(config)
        result = scenario.run()
        total = sum(result.log.column(c) for c in COLUMNS)
        gaps.append(np.abs(total - result.log.column("W_ctrl")).max())
    assert gaps[0] < 3e-3 * scenario.summary(result)["energy"]["total_abs_work_J"]
    assert 1.5 < gaps[0] / gaps[1] < 3.0  # first order: halves with the step


def test_shape_spring_work_is_minus_the_change_of_the_spring_energy():
    # Independent closed form: the spring's power is -d/dt (1/2 xE^T Kp xE) (docs/energy.md).
    scenario, result, _ = _run("consistent", "rk4")
    xE = result.log.block("xE")
    kp = scenario.controller.shape.kp
    spring = 0.5 * np.sum(kp * xE**2, axis=1)
    w = result.log.column("W_shape_spring")
    # the held spring force Kp xE(k) differs from the continuous one by O(dt): 2.5e-4 here
    assert np.abs(w - (spring[0] - spring)).max() < 1e-3 * spring[0]


def test_coupling_work_vanishes_in_consistent_mode_not_in_paper_mode():
    _, _, consistent = _run("consistent", "rk4")
    _, _, paper = _run("paper", "rk4")
    scale = consistent["energy"]["total_abs_work_J"]
    assert abs(consistent["energy"]["by_term"]["coupling_J"]) < 1e-6 * scale
    assert abs(paper["energy"]["by_term"]["coupling_J"]) > 100 * abs(
        consistent["energy"]["by_term"]["coupling_J"]
    )
