"""ControlOutput: the master side replaced as another site applied it."""

import dataclasses

import numpy as np

from teleop.configs import PairConfig
from teleop.simulation import Scenario


def test_with_master_side_equals_dataclasses_replace_field_by_field():
    scenario = Scenario.from_config(PairConfig.load("paper"))
    ctrl = scenario.controller
    q1, q2 = scenario.q1_0, scenario.q2_0
    ctrl.start(q1, np.zeros(len(q1)), q2, np.zeros(len(q2)))
    out = ctrl.step(q1, np.ones(len(q1)), q2, np.ones(len(q2)), np.zeros(len(q2)), 1e-3)
    s1 = scenario.master.update(q1 + 0.1, np.zeros(len(q1)))
    tau1, xE = np.array([1.0, -2.0]), np.array([0.3, 0.4])
    got = out.with_master_side(tau1, s1, xE, True)
    expected = dataclasses.replace(out, tau1=tau1, master=s1, xE=xE, saturated=True)
    for f in dataclasses.fields(out):
        assert getattr(got, f.name) is getattr(expected, f.name), f.name
