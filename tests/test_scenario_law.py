"""A law of your own in a whole scenario run: ``Scenario.from_config(config, law=...)``."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.configs.pair_config import PairConfig
from teleop.control import ControlLaw, LawInputs, LawTorques, StandardLaw
from teleop.decomposition import Decomposition
from teleop.errors import TeleopError
from teleop.simulation.scenario import Scenario

KP, KV = np.array([20.0, 10.0]), np.array([2.0, 1.0])  # [N/m], [N s/m]


class TaskSpring(ControlLaw):
    """A task-space spring-damper between the arms: f = Kp xE + Kv (xdot1 - xdot2) [N].

    tau1 = -J1^T f, tau2 = J2^T f [N m]; no null-space torque.
    """

    def torques(self, d: Decomposition, inputs: LawInputs) -> LawTorques:
        m, s = inputs.master, inputs.slave
        f = KP * inputs.xE + KV * (m.xdot - s.xdot)
        zero = np.zeros(len(f))
        return LawTorques(-m.J.T @ f, s.J.T @ f, zero, -f, np.zeros(len(s.v)), d.damped)


def _run(config: PairConfig, law=None):
    scenario = Scenario.from_config(config, law=law)
    return scenario, scenario.run().log.data


def test_the_standard_law_passed_explicitly_gives_the_default_run_bit_for_bit():
    config = PairConfig.load("paper").with_overrides(duration_s=0.2)
    _, default = _run(config)
    _, as_class = _run(config, StandardLaw)  # called with the scenario's gains
    assert as_class.shape == default.shape and as_class.shape[0] > 100
    assert as_class.tobytes() == default.tobytes()


def test_the_standard_law_through_a_link_gives_the_default_split_run_bit_for_bit():
    config = PairConfig.load("paper_delayed").with_overrides(duration_s=0.1)
    _, default = _run(config)
    _, chosen = _run(config, StandardLaw)
    assert chosen.tobytes() == default.tobytes()


def _check_spring_torques(scenario: Scenario, log: np.ndarray, columns: list[str], rows) -> None:
    """The logged torques are the spring's at the logged states (no gravity in the paper)."""
    master, slave = scenario.master, scenario.slave

    def block(name, k):
        return log[k, [i for i, c in enumerate(columns) if c.rsplit("_", 1)[0] == name]]

    for k in rows:
        s1 = master.update(block("q1", k), block("dq1", k))
        s2 = slave.update(block("q2", k), block("dq2", k))
        xE = block("x1", k) - block("x2", k)
        np.testing.assert_allclose(block("xE", k), xE, atol=1e-12)
        f = KP * xE + KV * (s1.J @ s1.v - s2.J @ s2.v)
        np.testing.assert_allclose(block("tau1", k), -s1.J.T @ f, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(block("tau2", k), s2.J.T @ f, rtol=1e-9, atol=1e-12)


def test_a_law_of_your_own_drives_the_whole_run():
    config = PairConfig.load("paper").with_overrides(duration_s=0.2)
    scenario = Scenario.from_config(config, law=TaskSpring())
    result = scenario.run()
    log, columns = result.log.data, result.log.columns
    _, default = _run(config)
    assert not np.array_equal(log, default)
    assert not log[:, columns.index("saturated")].any()
    _check_spring_torques(scenario, log, columns, [0, 1, 50, 199])


def test_a_law_function_gets_the_scenarios_own_gains_and_null_space_controller():
    config = PairConfig.load("paper").with_overrides(duration_s=0.2)
    scenario = Scenario.from_config(config, law=lambda shape, null: StandardLaw(shape, null))
    law, controller = scenario.controller.law, scenario.controller
    assert law.shape is controller.shape and law.null_space is controller.null_space
    assert controller.null_space is not None


def test_a_law_of_your_own_runs_at_the_slave_site_of_a_link():
    config = PairConfig.load("paper_delayed").with_overrides(duration_s=0.1)
    scenario = Scenario.from_config(config, law=TaskSpring())
    result = scenario.run()
    assert isinstance(scenario.controller.law, TaskSpring)
    _, default = _run(config)
    assert not np.array_equal(result.log.data, default)


def test_a_law_of_your_own_is_refused_with_the_controller_at_the_master_site():
    config = PairConfig.load("paper_delayed").with_overrides(
        {"link.controller_site": "master", "null_space.passivity": "none"}
    )
    with pytest.raises(TeleopError, match='controller_site = "master".*use "slave" or no') as e:
        Scenario.from_config(config, law=TaskSpring())
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("wrong", [42, "standard", lambda shape, null: None])
def test_an_object_that_is_no_law_is_refused_with_one_line(wrong):
    config = PairConfig.load("paper").with_overrides(duration_s=0.2)
    with pytest.raises(
        TeleopError, match="gives no control law; pass a teleop.control.ControlLaw"
    ) as e:
        Scenario.from_config(config, law=wrong)
    assert "\n" not in str(e.value)
