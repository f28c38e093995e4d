"""The integrators: one step against its closed form, convergence order, agreement."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.robot.loading import load_robot
from teleop.simulation import Scenario
from teleop.simulation.integrators import RK4, PairState, SemiImplicitEuler
from teleop.simulation.pair_dynamics import PairDynamics


@pytest.fixture(scope="module")
def free_pair():
    """The paper's arms without gravity, no hand, no wall: only the control torques act."""
    master = load_robot("phantom_omni_2dof", task="xy", gravity=False)
    slave = load_robot("planar_3r", task="xy", gravity=False)
    return PairDynamics(master, slave)


def _state(rng):
    return PairState(
        rng.uniform(-0.5, 0.5, 2),
        rng.standard_normal(2),
        rng.uniform(-1, 1, 3),
        rng.standard_normal(3),
    )


def test_semi_implicit_step_is_its_closed_form(free_pair):
    rng = np.random.default_rng(2)
    state, tau1, tau2, h = _state(rng), rng.standard_normal(2), rng.standard_normal(3), 1e-3
    works = np.zeros(3)
    out = SemiImplicitEuler(free_pair).step(0.0, state, tau1, tau2, h, works)
    m, s = free_pair.master, free_pair.slave
    w1 = state.v1 + h * m.forward_dynamics(state.q1, state.v1, tau1)  # ABA / CRBA, not the kernel
    w2 = state.v2 + h * s.forward_dynamics(state.q2, state.v2, tau2)
    np.testing.assert_allclose(out.v1, w1, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(out.v2, w2, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(out.q1, state.q1 + h * out.v1, atol=1e-15)
    work = h * (tau1 @ (state.v1 + w1) + tau2 @ (state.v2 + w2)) / 2
    np.testing.assert_allclose(works, [work, 0.0, 0.0], rtol=1e-10, atol=1e-18)


def test_rk4_step_error_falls_as_the_fifth_power_of_the_step(free_pair):
    rng = np.random.default_rng(4)
    state, tau1, tau2 = _state(rng), rng.standard_normal(2), rng.standard_normal(3)
    rk4 = RK4(free_pair)

    def one_step_error(h):
        coarse = rk4.step(0.0, state, tau1, tau2, h, np.zeros(3))
        fine = state
        for k in range(8):
            fine = rk4.step(k * h / 8, fine, tau1, tau2, h / 8, np.zeros(3))
        return np.abs(coarse.v2 - fine.v2).max()

    assert 24 < one_step_error(1e-2) / one_step_error(5e-3) < 44  # local error O(h^5): 2^5 = 32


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
