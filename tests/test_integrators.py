"""The Pinocchio plants' integrators: one step against its closed form, orders, agreement."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.operator import ImpedanceOperator, ReferencePath
from teleop.plants.loads import HandLoad
from teleop.plants.pinocchio_plant import RK4Plant, SemiImplicitPlant
from teleop.plants.plant import StepStart
from teleop.robot.loading import load_robot
from teleop.simulation import Scenario


@pytest.fixture(scope="module")
def free_slave():
    """The paper's slave without gravity: only the control torque acts."""
    return load_robot("planar_3r", task="xy", gravity=False)


def _state(rng, n=3):
    return rng.uniform(-1, 1, n), rng.standard_normal(n)


def test_semi_implicit_step_is_its_closed_form(free_slave):
    rng = np.random.default_rng(2)
    (q, v), tau, h = _state(rng), rng.standard_normal(3), 1e-3
    plant = SemiImplicitPlant(free_slave)
    plant.reset(q, v)
    out = plant.step(0.0, tau, h)
    w = v + h * free_slave.forward_dynamics(q, v, tau)  # ABA / CRBA, not the kernel
    np.testing.assert_allclose(out.v, w, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(out.q, q + h * out.v, atol=1e-15)
    assert out.W_control == pytest.approx(h * tau @ (v + w) / 2, rel=1e-10)
    assert out.W_external == 0.0
    assert plant.q is out.q and plant.v is out.v  # the step moved the plant


def test_semi_implicit_reuses_the_tick_state_it_is_given(free_slave):
    rng = np.random.default_rng(3)
    (q, v), tau = _state(rng), rng.standard_normal(3)
    fresh, reused = SemiImplicitPlant(free_slave), SemiImplicitPlant(free_slave)
    for plant in (fresh, reused):
        plant.reset(q, v)
    state = free_slave.update(q, v)
    a = fresh.step(0.0, tau, 1e-3)
    b = reused.step(0.0, tau, 1e-3, StepStart(state, reused.load(0.0, state)))
    np.testing.assert_array_equal(a.v, b.v)
    assert a.W_control == b.W_control


def test_rk4_step_error_falls_as_the_fifth_power_of_the_step(free_slave):
    rng = np.random.default_rng(4)
    (q, v), tau = _state(rng), rng.standard_normal(3)
    plant = RK4Plant(free_slave)

    def one_step_error(h):
        plant.reset(q, v)
        coarse = plant.step(0.0, tau, h)
        plant.reset(q, v)
        fine = plant.advance(0.0, tau, h / 8, substeps=8)
        return np.abs(coarse.v - fine.v).max()

    assert 24 < one_step_error(1e-2) / one_step_error(5e-3) < 44  # local error O(h^5): 2^5 = 32


def test_advance_sums_the_works_of_its_substeps(free_slave):
    rng = np.random.default_rng(5)
    (q, v), tau = _state(rng), rng.standard_normal(3)
    plant = RK4Plant(free_slave)
    plant.reset(q, v)
    whole = plant.advance(0.0, tau, 1e-3, substeps=4)
    plant.reset(q, v)
    parts = [plant.step(k * 1e-3, tau, 1e-3) for k in range(4)]
    np.testing.assert_array_equal(whole.v, parts[-1].v)
    assert whole.W_control == pytest.approx(sum(p.W_control for p in parts), rel=1e-14)


def test_rk4_balance_of_one_arm_under_a_hand_closes_to_its_order():
    """E(t) - E(0) = W_control + W_external for the master pulled by the scripted hand."""
    master = load_robot("phantom_omni_2dof", task="xy", gravity=True)
    q0 = np.array([0.3, -0.6])
    x0 = master.update(q0).x
    path = ReferencePath([0.0, 0.5], [x0, x0 + [0.03, -0.02]])
    hand = ImpedanceOperator(path, [300.0, 300.0], [5.0, 5.0])
    plant = RK4Plant(master, HandLoad(hand))
    plant.reset(q0, np.zeros(2))
    tau = np.array([0.01, -0.01])  # [N m], a held torque that does work too

    def energy():
        s = master.update(plant.q, plant.v)
        return s.kinetic_energy + s.potential_energy

    e0, w_control, w_external, total = energy(), 0.0, 0.0, 0.0
    for k in range(500):
        out = plant.step(k * 1e-3, tau, 1e-3)
        w_control, w_external = w_control + out.W_control, w_external + out.W_external
        total += abs(out.W_control) + abs(out.W_external)
    assert abs(w_external) > 1e-6 and abs(w_control) > 1e-4  # both did work
    assert abs(energy() - e0 - w_control - w_external) < 1e-7 * total


@pytest.fixture(scope="module")
def paper_integrator_runs():
    """The paper config for 6 s with RK4, and semi-implicit Euler at 1 and 2 kHz physics."""
    base = PairConfig.load("paper").with_overrides(duration_s=6.0)
    runs = {}
    for integrator, rate in (("rk4", 1000.0), ("semi_implicit", 1000.0), ("semi_implicit", 2000.0)):
        config = base.with_overrides(integrator=integrator, physics_rate_hz=rate)
        runs[integrator, rate] = Scenario.from_config(config).run()
    return runs


def test_semi_implicit_balance_closes_and_converges_at_first_order(paper_integrator_runs):
    from teleop.simulation.summary import energy_figures

    def residual(key):
        return energy_figures(paper_integrator_runs[key].log)["balance_residual_rel"]

    coarse, fine = residual(("semi_implicit", 1000.0)), residual(("semi_implicit", 2000.0))
    assert coarse < 1e-4
    assert 0.35 < fine / coarse < 0.65  # halving the step halves the error
    assert residual(("rk4", 1000.0)) < 0.05 * fine


def test_semi_implicit_tracks_rk4_and_converges_to_it(paper_integrator_runs):
    ref = paper_integrator_runs["rk4", 1000.0].log.block("x2")

    def deviation(rate):
        return np.abs(paper_integrator_runs["semi_implicit", rate].log.block("x2") - ref).max()

    assert deviation(1000.0) < 1e-4  # [m], against a motion of about 0.1 m
    assert 0.35 < deviation(2000.0) / deviation(1000.0) < 0.65
