"""The split with the controller at the master site (docs/delay.md, section 7).

The master site runs the controller on its own state and the newest slave state packet and
applies tau1 at once; the slave site receives the task force f2 and applies
J2(q2)^T f2 + tau_null(q2, v2) + g2(q2) with its own state. The controller's slave torque is
the slave rows of S^T [tau_L; tau_E] plus the null-space torque (37), so

    tau2 - g2 - tau_null = J2^T f2,   f2 = Phi^T tau_L - tau_E,

and a zero-delay link carrying f2 gives the run without a link.
"""

import numpy as np
import pytest
from link_helpers import OMNI_PANDA, assert_same_figures, summary_figures

from teleop.cli.main import main
from teleop.configs import PairConfig
from teleop.errors import ConfigError
from teleop.jit.slave_site_kernel import transpose_solve
from teleop.link import Packet
from teleop.simulation import Scenario
from teleop.sites import CommandedSlaveSite, MasterControlledSplit
from teleop.sites.command_messages import SlaveStateMessage

PAIRS = {"paper": "paper", "omni3_panda": OMNI_PANDA}
MASTER = {"link.controller_site": "master"}


def _config(pair: str, **overrides) -> PairConfig:
    spec = PAIRS[pair]
    config = PairConfig.load(spec) if isinstance(spec, str) else PairConfig.from_dict(spec)
    return config.with_overrides(overrides) if overrides else config


@pytest.mark.parametrize("pair", sorted(PAIRS))
def test_an_ideal_link_with_the_controller_at_the_master_gives_todays_run(pair):
    config = _config(pair)
    config = config.with_overrides(duration_s=min(3.0, config.model.duration_s))
    reference = Scenario.from_config(config)
    expected = dict(summary_figures(reference.summary(reference.run())))
    rate = config.model.control_rate_hz
    scenario = Scenario.from_config(config.with_overrides({**MASTER, "link.rate_hz": rate}))
    split = scenario.simulator.controller
    assert isinstance(split, MasterControlledSplit)
    assert split.slave_site.null_space is not None  # the slave site's own null torque is used
    result = scenario.run()
    summary = scenario.summary(result)
    assert_same_figures(dict(summary_figures(summary)), expected)
    assert summary["link"]["controller_site"] == "master"
    stats = split.packet_stats()
    assert stats["lost"] == stats["late_dropped"] == 0 and stats["sent"] > 0
    # no delay: the controller saw the true error
    np.testing.assert_array_equal(split.record.xE_delayed, result.log.block("xE")[-1])


def _pinv_null_torque(s2, tau_n, damping, mode):
    """N (tau_n - D v_N) from textbook inverses (numpy), eq. (37)."""
    J, M, n = s2.J, s2.M, len(s2.v)
    if mode == "paper":
        Jg = np.linalg.pinv(J)
        N = np.eye(n) - Jg @ J
    else:
        Minv = np.linalg.inv(M)
        Jg = Minv @ J.T @ np.linalg.inv(J @ Minv @ J.T)
        N = np.eye(n) - J.T @ Jg.T
    v_null = s2.v - Jg @ (J @ s2.v)
    return N @ (tau_n - damping * v_null)


def _outputs(scenario: Scenario, count: int, seed: int):
    """The controller's outputs at ``count`` random states near the start, unsaturated."""
    ctrl, arms = scenario.controller, (scenario.master, scenario.slave)
    rng = np.random.default_rng(seed)
    for _ in range(count):
        (q1, v1), (q2, v2) = (
            (a.integrate(q0, 0.2 * rng.standard_normal(a.nv), 1.0), 0.3 * rng.standard_normal(a.nv))
            for a, q0 in zip(arms, (scenario.q1_0, scenario.q2_0), strict=True)
        )
        out = ctrl.step(q1, v1, q2, v2, 0.1 * rng.standard_normal(len(v2)), 1e-3, v1.copy())
        if not (out.saturated or out.damped):
            yield out


@pytest.mark.parametrize("mode", ["paper", "consistent"])
@pytest.mark.parametrize("pair", sorted(PAIRS))
def test_the_slave_torque_is_the_sent_force_through_j2_plus_the_slave_sites_null_torque(pair, mode):
    scenario = Scenario.from_config(_config(pair, mode=mode))
    null = scenario.controller.null_space
    site = CommandedSlaveSite(scenario.slave, null, scenario.controller.decomposition, None)
    outputs = list(_outputs(scenario, 30, seed=7))
    assert len(outputs) >= 10
    for out in outputs:
        s2 = out.slave
        f2 = transpose_solve(s2.J, out.tau2 - s2.g - out.tau_null)
        expected = out.decomposition.Phi.T @ out.tau_L - out.tau_E  # slave rows of S^T
        np.testing.assert_allclose(f2, expected, rtol=1e-9, atol=1e-12)
        tau_null = site.null_torque(s2)
        reference = _pinv_null_torque(s2, null.gradient_torque(s2), null.gains.damping, mode)
        atol = 1e-10 * max(np.abs(out.tau2).max(), 1e-9)
        np.testing.assert_allclose(tau_null, reference, rtol=0, atol=atol)
        np.testing.assert_allclose(tau_null, out.tau_null, rtol=0, atol=atol)
        assert np.abs(f2).max() > 1e-6 and np.abs(tau_null).max() > 1e-9  # both real


def _run(pair: str, passivity: str, duration: float, **link):
    overrides = {f"link.{key}": value for key, value in link.items()}
    config = _config(pair, duration_s=duration, **{**MASTER, **overrides})
    config = config.with_overrides({"link.passivity": passivity})
    scenario = Scenario.from_config(config)
    split = scenario.simulator.controller
    books = []
    result = scenario.run(on_tick=lambda t, log: books.append(split.record))
    return result, split, books


def test_without_passivity_a_long_delay_destabilises_the_paper_pair():
    result, split, books = _run("paper", "none", 4.0, delay_ms=100.0)
    assert result.diverged is not None and min(r.W_link for r in books) < -1.0


CASES = {
    "paper_2x100ms": ("paper", 4.0, {"delay_ms": 100.0}),
    "omni3_panda_2x50ms_jitter_loss": (
        "omni3_panda", 4.0, {"delay_ms": 50.0, "jitter_ms": 10.0, "loss": 0.05}
    ),
}  # fmt: skip


@pytest.mark.parametrize("passivity", ["tdpa", "tank"])
@pytest.mark.parametrize("case", sorted(CASES))
def test_tdpa_and_tanks_keep_the_delayed_pair_stable(case, passivity):
    pair, duration, link = CASES[case]
    result, split, books = _run(pair, passivity, duration, **link)
    assert result.diverged is None
    W_min = min(r.W_link for r in books)
    levels = np.array([(r.H_master, r.H_slave) for r in books])
    if passivity == "tdpa":  # the link is passive, and the controllers did work for it
        assert W_min >= -1e-9 and books[-1].E_pc > 0 and np.isnan(levels).all()
    else:  # the tanks hold the books: they never run below empty
        assert levels.min() >= 0.0
    assert max(np.abs(r.xE_delayed).max() for r in books) < 0.2  # start error 0.107 m


def test_the_tanks_books_close_over_a_lossy_run():
    tank = {"initial_J": 0.1, "max_J": 1.0, "desired_J": 0.02, "transfer_fraction": 0.05}
    _, split, books = _run("paper", "tank", 2.0, delay_ms=30.0, loss=0.1, seed=2, tank=tank)
    tanks = (split.master_site.passivity.tank, split.slave_site.passivity.tank)
    assert [t.balance_J() - t.level for t in tanks] == pytest.approx([0, 0], abs=1e-12)
    # both tanks: what they started with and booked, less what was lost on the way
    flows = sum(t.params.initial_J + t.stored_J - t.drawn_J - t.level for t in tanks)
    assert flows == pytest.approx(books[-1].E_pc, abs=1e-12)
    assert all(t.overflow_J == 0 for t in tanks)  # E_pc is all energy lost on the way
    assert sum(t.sent_J - t.received_J for t in tanks) > 1e-5


def test_the_log_names_the_force_each_arm_applied():
    result, split, books = _run("paper", "none", 0.2, delay_ms=8.0)
    names = [g.name for g in result.log.layout.groups]
    assert {"W_link", "E_pc", "H_master", "H_slave", "f1_k", "f2_k", "xE_delayed"} <= set(names)
    s1 = split.master_state
    J1, tau1 = s1.J, result.log.block("tau1")[-1]
    np.testing.assert_allclose(J1.T @ books[-1].f1_k, tau1 - s1.g, atol=1e-12)


@pytest.mark.parametrize(
    "overrides, key",
    [
        ({"link.controller_site": "both"}, "link.controller_site"),
        ({**MASTER, "null_space.passivity": "tank"}, "null_space.passivity"),
    ],
)
def test_bad_controller_site_settings_are_one_line_errors(overrides, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")) as info:
        Scenario.from_config(_config("paper", **overrides))
    assert "\n" not in str(info.value)


def test_the_two_process_sites_refuse_the_master_controller_site(tmp_path, capsys):
    out = tmp_path / "run"
    argv = ["site", "slave", "paper_delayed", "--listen", "0", "--out", str(out),
            "--set", 'link.controller_site="master"']  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "link.controller_site" in err and "simulated" in err
    assert not out.exists()


def test_a_slave_torque_the_controller_clipped_is_sent_as_the_laws_task_force():
    scenario = Scenario.from_config(_config("paper", **MASTER))
    site = scenario.simulator.controller.master_site
    m, s = scenario.master, scenario.slave
    site.start(scenario.q1_0, np.zeros(m.nv), scenario.q2_0, np.zeros(s.nv))
    limit2 = np.asarray(s.limits.effort, float)
    rng = np.random.default_rng(3)
    clipped = 0
    for _ in range(40):  # fast states: the slave torque hits its effort limit
        s1 = m.update(scenario.q1_0, 20.0 * rng.standard_normal(m.nv))
        s2 = s.update(scenario.q2_0, 20.0 * rng.standard_normal(s.nv))
        packet = Packet(0, 0.0, SlaveStateMessage(s2, np.zeros(s.nv), 0.0))
        step = site.control(packet, s1, 1e-3, np.zeros(m.nv), False)
        out = step.out
        if not np.any(np.abs(out.tau2) >= limit2) or out.damped:
            continue
        _, tau2_law = out.decomposition.joint_torques(out.tau_L, out.tau_E)  # S^T, unclipped
        np.testing.assert_allclose(s2.J.T @ step.f2, tau2_law, rtol=1e-9, atol=1e-12)
        assert not np.allclose(s2.J.T @ step.f2, out.tau2 - s2.g - out.tau_null)
        clipped += 1
    assert clipped >= 3
