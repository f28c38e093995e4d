"""The human-torque observer (47)-(50) estimates a torque it does not measure."""

from __future__ import annotations

import numpy as np

from teleop.observer import HumanTorqueObserver


def test_observer_converges_to_a_constant_human_torque(master):
    obs = HumanTorqueObserver([50.0, 40.0], [2.5, 2.0])
    q, v = np.array([0.26, -0.37]), np.zeros(2)
    tau_h = np.array([0.02, -0.01])
    dt = 1e-3
    obs.reset(v)
    estimate = np.zeros(2)
    for _ in range(8000):
        st = master.update(q, v)
        estimate = obs.update(st, dt)
        tau1 = -0.05 * v  # some damping controller
        obs.commit(tau1)
        qdd = master.forward_dynamics(q, v, tau1 + tau_h)
        v = v + dt * qdd
        q = q + dt * v
    np.testing.assert_allclose(estimate, tau_h, atol=2e-4)


def test_observer_reads_zero_without_a_human(master):
    obs = HumanTorqueObserver([50.0, 40.0], [2.5, 2.0])
    q, v = np.array([0.26, -0.37]), np.zeros(2)
    obs.reset(v)
    for _ in range(100):
        est = obs.update(master.update(q, v), 1e-3)
        obs.commit(np.zeros(2))
    np.testing.assert_allclose(est, 0.0, atol=1e-15)
