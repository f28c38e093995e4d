"""The compiled standard law against the same law written in Python on the full decomposition.

The Python law below is this test's own (numpy on the named blocks of ``Decomposition``); it
also exercises the extension point, :class:`ControlLaw`.
"""

from __future__ import annotations

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.control import (
    ControlLaw,
    LawInputs,
    LawTorques,
    NullSpaceController,
    ShapeGains,
    StandardLaw,
    TeleopController,
)
from teleop.decomposition import Decomposition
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


class NumpyStandardLaw(ControlLaw):
    """Eqs. (32), (35), (37) with numpy on the full decomposition's blocks."""

    def __init__(self, shape: ShapeGains, null_space: NullSpaceController | None):
        self.shape, self.null_space = shape, null_space

    def torques(self, d: Decomposition, inputs: LawInputs) -> LawTorques:
        n1 = d.master.Jinv.shape[0]
        f = d.S_inv.T @ np.concatenate([inputs.tau_h, inputs.tau_e])  # (28)-(29)
        tau_fE = f[len(d.xE) :]
        tau_E = d.C_EL @ d.xL_dot - self.shape.kv * d.xE_dot - self.shape.kp * d.xE - tau_fE
        tau_L = d.C_LE @ d.xE_dot
        tau = d.S.T @ np.concatenate([tau_L, tau_E])
        s2, null = inputs.slave, self.null_space
        tau_null = np.zeros(len(s2.v))
        if null is not None:
            v_null = s2.v - d.slave.Jinv @ (s2.J @ s2.v)
            tau_null = d.slave.N @ (null.gradient_torque(s2) - null.gains.damping * v_null)
        return LawTorques(tau[:n1], tau[n1:], tau_L, tau_E, tau_null, d.damped)


def _scenario(pair: str, mode: str) -> Scenario:
    spec = PAIRS[pair]
    config = PairConfig.load(spec) if isinstance(spec, str) else PairConfig.from_dict(spec)
    return Scenario.from_config(config.with_overrides(mode=mode))


def _controllers(scenario: Scenario) -> tuple[TeleopController, TeleopController]:
    """(compiled, numpy) controllers of the scenario, unclipped, with the true human torque."""
    c = scenario.controller
    laws = StandardLaw(c.shape, c.null_space), NumpyStandardLaw(c.shape, c.null_space)
    parts = c.master, c.slave, c.decomposition, c.shape
    return tuple(
        TeleopController(*parts, c.null_space, None, c.mapping, saturate=False, law=law)
        for law in laws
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


def test_the_default_law_is_the_compiled_standard_law():
    scenario = _scenario("paper", "consistent")
    assert type(scenario.controller.law) is StandardLaw


@pytest.mark.parametrize("mode", ["paper", "consistent"])
@pytest.mark.parametrize("pair", sorted(PAIRS))
def test_compiled_law_matches_the_law_in_numpy_on_the_full_decomposition(pair, mode):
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
    fast, ref = _controllers(scenario)  # they share the shape and null-space gains
    rng = np.random.default_rng(5)
    q1, v1, q2, v2, tau_e = next(_random_states(scenario, rng, 1))
    before = fast.step(q1, v1, q2, v2, tau_e, 1e-3, v1.copy())
    fast.shape.kp = list(3.0 * fast.shape.kp)  # any sequence will do
    fast.null_space.gains.damping = 2.0 * fast.null_space.gains.damping + 0.5
    after = fast.step(q1, v1, q2, v2, tau_e, 1e-3, v1.copy())
    assert np.abs(after.tau_E - before.tau_E).max() > 1e-6
    assert np.abs(after.tau_null - before.tau_null).max() > 1e-9
    _assert_same(after, ref.step(q1, v1, q2, v2, tau_e, 1e-3, v1.copy()))


def test_a_scalar_null_space_damping_acts_on_every_joint():
    scenario = _scenario("omni3_panda_mapped", "consistent")
    fast, ref = _controllers(scenario)
    rng = np.random.default_rng(11)
    q1, v1, q2, v2, tau_e = next(_random_states(scenario, rng, 1))
    fast.null_space.gains.damping = 0.7
    assert fast.null_space.gains.damping.shape == (1,)
    _assert_same(fast.step(q1, v1, q2, v2, tau_e, 1e-3), ref.step(q1, v1, q2, v2, tau_e, 1e-3))


class LockedDamping(ControlLaw):
    """The example of docs/control_laws.md: the standard law plus damping on xL_dot."""

    def __init__(self, shape: ShapeGains, damping: float):
        self.shape, self.damping = shape, damping

    def torques(self, d: Decomposition, inputs: LawInputs) -> LawTorques:
        _, tau_fE = d.split_forces(inputs.tau_h, inputs.tau_e)
        tau_E = d.C_EL @ d.xL_dot - self.shape.kv * d.xE_dot - self.shape.kp * d.xE - tau_fE
        tau_L = d.C_LE @ d.xE_dot - self.damping * d.xL_dot
        return self.realize(d, tau_L, tau_E)


def test_a_law_in_python_is_what_runs_when_chosen():
    scenario = _scenario("omni3_panda_mapped", "consistent")
    c = scenario.controller
    parts = c.master, c.slave, c.decomposition, c.shape
    plain = TeleopController(*parts, mapping=c.mapping, saturate=False)
    law = LockedDamping(c.shape, 3.0)
    damped = TeleopController(*parts, mapping=c.mapping, saturate=False, law=law)
    q1, v1, q2, v2, tau_e = next(_random_states(scenario, np.random.default_rng(2), 1))
    a = plain.step(q1, v1, q2, v2, tau_e, 1e-3, v1.copy())
    b = damped.step(q1, v1, q2, v2, tau_e, 1e-3, v1.copy())
    d = b.decomposition
    np.testing.assert_allclose(b.tau_L, a.tau_L - 3.0 * d.xL_dot, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(b.tau_E, a.tau_E, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(
        np.concatenate([b.tau1, b.tau2]) - np.concatenate([a.tau1, a.tau2]),
        d.S.T @ np.concatenate([-3.0 * d.xL_dot, np.zeros(len(d.xE))]),
        atol=1e-9,
    )


@pytest.mark.parametrize("mode", ["paper", "consistent"])
@pytest.mark.parametrize("pair", sorted(PAIRS))
def test_term_torques_are_s_transpose_of_each_task_force_and_add_up_to_the_law(pair, mode):
    scenario = _scenario(pair, mode)
    c = scenario.controller
    law = StandardLaw(c.shape, c.null_space)
    rng = np.random.default_rng(11)
    for q1, v1, q2, v2, tau_e in _random_states(scenario, rng, 10):
        s1, s2 = c.master.update(q1, v1), c.slave.update(q2, v2)
        c.mapping.start(s1, s2)
        s1m = c.mapping.apply(s1)
        d = c.decomposition.decompose(s1m, s2)
        out = law.evaluate(s1m, s2, d.xE, v1.copy(), tau_e, c.decomposition)
        tau_fE = (d.S_inv.T @ np.concatenate([v1, tau_e]))[len(d.xE) :]
        zero = np.zeros(len(d.xE))
        forces = [
            (zero, -c.shape.kp * d.xE),
            (zero, -c.shape.kv * d.xE_dot),
            (zero, -tau_fE),
            (d.C_LE @ d.xE_dot, d.C_EL @ d.xL_dot),
        ]
        for row, (f_L, f_E) in enumerate(forces):
            want = d.S.T @ np.concatenate([f_L, f_E])
            assert np.allclose(out.terms[row], want, rtol=1e-9, atol=1e-12 * np.abs(want).max())
        total = out.terms.sum(axis=0)
        n1 = len(v1)
        assert np.allclose(total[:n1], out.tau1, atol=1e-12 * max(np.abs(out.tau1).max(), 1))
        assert np.allclose(total[n1:], out.tau2 + out.tau_null, atol=1e-12 * np.abs(total).max())
        v_null = s2.v - d.slave.Jinv @ (s2.J @ s2.v)
        grad = d.slave.N @ c.null_space.gradient_torque(s2)
        damp = -d.slave.N @ (c.null_space.gains.damping * v_null)
        assert np.allclose(out.terms[4, n1:], grad, atol=1e-12 * max(np.abs(grad).max(), 1e-9))
        assert np.allclose(out.terms[5, n1:], damp, atol=1e-10 * max(np.abs(damp).max(), 1e-9))
