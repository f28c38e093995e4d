"""Plants: the tick's dynamics reach only a plant on the controller's model; loads once."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.environment import CompositeEnvironment, Wall
from teleop.jit.semi_implicit_kernel import semi_implicit_works
from teleop.plants.loads import EnvironmentLoad
from teleop.plants.pinocchio_plant import RK4Plant, SemiImplicitPlant
from teleop.plants.plant import ExternalLoad
from teleop.simulation import Scenario, Simulator


class WatchedRK4(RK4Plant):
    """RK4 that records the StepStart each of its steps is given."""

    def __init__(self, robot, external):
        super().__init__(robot, external)
        self.starts = []

    def step(self, t, tau, h, start=None):
        self.starts.append(start)
        return super().step(t, tau, h, start)


@pytest.fixture(scope="module")
def two_scenarios():
    config = PairConfig.load("paper").with_overrides(duration_s=0.5)
    return Scenario.from_config(config), Scenario.from_config(config)


def _run_with(scenario, master_robot, slave_robot):
    sim = scenario.simulator
    plants = (
        WatchedRK4(master_robot, sim.master_plant.external),
        WatchedRK4(slave_robot, sim.slave_plant.external),
    )
    ours = Simulator(
        scenario.master,
        scenario.slave,
        scenario.controller,
        sim.environment,
        sim.operator,
        plants=plants,
    )
    return ours.run(0.5, scenario.q1_0, scenario.q2_0), plants


def test_a_plant_on_the_controllers_model_gets_the_tick_state_at_every_tick(two_scenarios):
    a, _ = two_scenarios
    result, plants = _run_with(a, a.master, a.slave)
    for plant in plants:
        assert len(plant.starts) == result.log.rows - 1  # one step per interval
        assert all(s is not None for s in plant.starts)


def test_a_plant_on_another_model_gets_no_tick_state_and_moves_the_same(two_scenarios):
    a, b = two_scenarios
    result, plants = _run_with(a, b.master, b.slave)  # same arms, other Robot objects
    assert all(s is None for plant in plants for s in plant.starts)
    reference = b.run()
    np.testing.assert_allclose(result.log.block("x2"), reference.log.block("x2"), atol=1e-12)
    np.testing.assert_allclose(
        result.log.column("W_ctrl"), reference.log.column("W_ctrl"), rtol=1e-9, atol=1e-15
    )


def test_environment_load_is_the_jacobian_transpose_of_the_wall_force(two_scenarios):
    a, _ = two_scenarios
    s2 = a.slave.update(a.q2_0, np.array([0.1, -0.2, 0.3]))
    wall = Wall([([0.0, 0.0], [1.0, 0.0])], stiffness=1000.0)  # solid where x < 0
    kin = SimpleNamespace(x=np.array([-0.004, 0.1]), xdot=s2.xdot * 0, J=s2.J, R=None)
    load = EnvironmentLoad(CompositeEnvironment([wall]))(0.0, kin)
    np.testing.assert_allclose(load.f, [4.0, 0.0], rtol=1e-14)  # Ks d n, 4 mm deep [N]
    np.testing.assert_allclose(load.tau, s2.J[:2].T @ [4.0, 0.0], rtol=1e-14)


def test_semi_implicit_plant_without_external_force_feels_none(two_scenarios):
    a, _ = two_scenarios
    plant = SemiImplicitPlant(a.slave)
    plant.reset(a.q2_0, np.zeros(3))
    load = plant.load(0.0, a.slave.update(a.q2_0))
    assert load.f is None and np.all(load.tau == 0) and load.tau.shape == (3,)
    assert plant.step(0.0, np.ones(3), 1e-3).W_external == 0.0


def test_semi_implicit_works_are_the_mean_velocity_rule_of_the_kernel(two_scenarios, rng):
    a, _ = two_scenarios
    tau, tau_ext, v0 = (rng.uniform(-0.3, 0.3, 3) for _ in range(3))
    plant = SemiImplicitPlant(a.slave, lambda t, kin: ExternalLoad(tau_ext, None))
    plant.reset(a.q2_0, v0)
    step = plant.step(0.0, tau, 1e-3)
    works = semi_implicit_works(v0, step.v, tau, tau_ext, 1e-3)  # the MuJoCo plant's
    assert (step.W_control, step.W_external) == works
    mean = 0.5 * (v0 + step.v)
    np.testing.assert_allclose(works, [1e-3 * tau @ mean, 1e-3 * tau_ext @ mean], rtol=1e-14)
