"""The site split loses nothing: the master's torque is J1^T of one task force (docs/delay.md).

With the controller at the slave site, the master site receives a task force f1 and applies
J1(q1)^T f1 plus its gravity compensation. The controller's master torque is the first block
of S^T [tau_L; tau_E] with S = [[Psi J1, Phi J2], [J1, -J2]], so it is J1^T f1 with

    f1 = Psi^T tau_L + tau_E,   Psi = I - Phi,

and a zero-delay link carrying f1 reproduces today's torque exactly.
"""

import numpy as np
import pytest

from teleop.configs import PairConfig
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
}


def _scenario(pair: str, mode: str) -> Scenario:
    spec = PAIRS[pair]
    config = PairConfig.load(spec) if isinstance(spec, str) else PairConfig.from_dict(spec)
    return Scenario.from_config(config.with_overrides(mode=mode))


@pytest.mark.parametrize("mode", ["paper", "consistent"])
@pytest.mark.parametrize("pair", sorted(PAIRS))
def test_master_torque_is_the_jacobian_transpose_of_one_task_force(pair, mode):
    scenario = _scenario(pair, mode)
    ctrl = scenario.controller
    m, s = scenario.master, scenario.slave
    rng = np.random.default_rng(4)
    checked = 0
    for _ in range(20):
        q1 = m.integrate(scenario.q1_0, 0.2 * rng.standard_normal(m.nv), 1.0)
        q2 = s.integrate(scenario.q2_0, 0.2 * rng.standard_normal(s.nv), 1.0)
        v1, v2 = 0.3 * rng.standard_normal(m.nv), 0.3 * rng.standard_normal(s.nv)
        out = ctrl.step(q1, v1, q2, v2, 0.1 * rng.standard_normal(s.nv), 1e-3, v1.copy())
        if out.saturated:
            continue
        Phi = out.decomposition.Phi
        f1 = (np.eye(len(Phi)) - Phi).T @ out.tau_L + out.tau_E
        g1 = out.master.g if m.has_gravity else 0.0
        tau1_split = out.mapped_master.J.T @ f1
        scale = max(np.abs(out.tau1).max(), 1e-9)
        np.testing.assert_allclose(out.tau1 - g1, tau1_split, rtol=0, atol=1e-11 * scale)
        assert np.abs(f1).max() > 1e-6  # a real force, not a trivial zero
        checked += 1
    assert checked >= 10
