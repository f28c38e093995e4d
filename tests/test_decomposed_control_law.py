"""The compiled control law against the reference path (full decomposition + controllers)."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.control import TeleopController
from teleop.simulation import Scenario

PAIRS = {
    "paper": "paper",
    "omni3_panda_mapped": {
        "name": "omni3_panda",
        "task": {"axes": "xyz"},
        "master": {"urdf": "phantom_omni_3dof"},
        "slave": {"urdf": "panda"},
        "mapping": {"scale": 1.5, "rotation_rpy": [0.0, 0.0, 0.4]},
    },
    "ur5_panda_pose": {
        "name": "ur5_panda",
        "task": {"axes": "pose"},
        "master": {"urdf": "ur5"},
        "slave": {"urdf": "panda"},
    },
}


def _scenario(pair: str, mode: str) -> Scenario:
    spec = PAIRS[pair]
    config = PairConfig.load(spec) if isinstance(spec, str) else PairConfig.from_dict(spec)
    return Scenario.from_config(config.with_overrides(mode=mode))


def _controllers(scenario: Scenario) -> tuple[TeleopController, TeleopController]:
    """(compiled, reference) controllers of the scenario, unclipped, with the true human torque."""
    c = scenario.controller
    return tuple(
        TeleopController(
            c.master,
            c.slave,
            c.decomposition,
            c.shape,
            c.locked,
            c.null_space,
            None,
            c.mapping,
            saturate=False,
            compiled=compiled,
        )  # fmt: skip
        for compiled in (True, False)
    )


def _random_states(scenario: Scenario, rng, count: int, spread: float = 0.3):
    m, s = scenario.master, scenario.slave
    for _ in range(count):
        q1 = m.integrate(scenario.q1_0, spread * rng.standard_normal(m.nv), 1.0)
        q2 = s.integrate(scenario.q2_0, spread * rng.standard_normal(s.nv), 1.0)
        v1, v2 = rng.standard_normal(m.nv), rng.standard_normal(s.nv)
        yield q1, v1, q2, v2, rng.standard_normal(s.nv)


def _assert_same(fast, ref, rtol=1e-9):
    for name in ("tau1", "tau2", "tau_L", "tau_E", "tau_null", "xE"):
        a, b = getattr(fast, name), getattr(ref, name)
        scale = max(np.abs(b).max(), 1e-12)
        assert np.abs(a - b).max() <= rtol * scale, (name, a, b)
    assert fast.damped == ref.damped


@pytest.mark.parametrize("mode", ["paper", "consistent"])
@pytest.mark.parametrize("pair", sorted(PAIRS))
def test_compiled_law_matches_the_full_decomposition(pair, mode):
    scenario = _scenario(pair, mode)
    fast, ref = _controllers(scenario)
    rng = np.random.default_rng(7)
    for q1, v1, q2, v2, tau_e in _random_states(scenario, rng, 20):
        out_fast = fast.step(q1, v1, q2, v2, tau_e, 1e-3, tau_h_true=v1.copy())
        out_ref = ref.step(q1, v1, q2, v2, tau_e, 1e-3, tau_h_true=v1.copy())
        _assert_same(out_fast, out_ref)


def test_compiled_law_matches_near_a_singularity_where_the_inverse_is_damped():
    scenario = _scenario("paper", "consistent")
    fast, ref = _controllers(scenario)
    q2 = np.array([0.0, 1e-4, -1e-4])  # the slave stretched out: J2 nearly rank one
    rng = np.random.default_rng(3)
    v1, v2 = rng.standard_normal(2), rng.standard_normal(3)
    out_fast = fast.step(scenario.q1_0, v1, q2, v2, np.zeros(3), 1e-3, v1.copy())
    out_ref = ref.step(scenario.q1_0, v1, q2, v2, np.zeros(3), 1e-3, v1.copy())
    assert out_ref.damped
    _assert_same(out_fast, out_ref)


def test_control_output_gives_the_full_decomposition_on_demand():
    scenario = _scenario("paper", "consistent")
    ctrl = scenario.controller
    out = ctrl.step(scenario.q1_0, np.ones(2), scenario.q2_0, np.ones(3), np.zeros(3), 1e-3)
    d = out.decomposition
    np.testing.assert_allclose(d.xE, out.xE)
    np.testing.assert_allclose(d.C_LE @ d.xE_dot, out.tau_L, rtol=1e-9, atol=1e-15)


def test_gains_changed_after_construction_take_effect():
    scenario = _scenario("omni3_panda_mapped", "consistent")
    fast, ref = _controllers(scenario)  # they share the shape and null-space controllers
    rng = np.random.default_rng(5)
    q1, v1, q2, v2, tau_e = next(_random_states(scenario, rng, 1))
    before = fast.step(q1, v1, q2, v2, tau_e, 1e-3, v1.copy())
    fast.shape.kp = list(3.0 * fast.shape.kp)  # any sequence will do
    fast.null_space.damping = 2.0 * np.asarray(fast.null_space.damping) + 0.5
    after = fast.step(q1, v1, q2, v2, tau_e, 1e-3, v1.copy())
    assert np.abs(after.tau_E - before.tau_E).max() > 1e-6
    assert np.abs(after.tau_null - before.tau_null).max() > 1e-9
    _assert_same(after, ref.step(q1, v1, q2, v2, tau_e, 1e-3, v1.copy()))
