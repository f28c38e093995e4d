"""The split loop: master site, link, slave site (docs/delay.md, section 1)."""

import numpy as np
import pytest
from link_helpers import OMNI_PANDA, assert_same_figures, summary_figures

from teleop.configs import PairConfig
from teleop.link import ChannelParams, Link, Packet, SimulatedChannel, simulated_link
from teleop.passivity import TankParams
from teleop.robot.loading import load_robot
from teleop.simulation import Scenario
from teleop.sites import build_split
from teleop.sites.layouts import StateMessage, force_codec, state_codec


def _split_scenario(
    config: PairConfig, channel: ChannelParams, passivity="none", seed=0, tank=None
):
    """The config's scenario with its controller replaced by the two sites and a link."""
    scenario = Scenario.from_config(config)
    controller = scenario.controller
    observer, controller.observer = controller.observer, None  # the observer moves to the master
    link = simulated_link(channel, channel, seed)
    saturate = scenario.config.model.saturate_torques
    split = build_split(controller, observer, link, passivity, tank=tank, saturate=saturate)
    scenario.simulator.controller = split
    return scenario, split


@pytest.mark.parametrize("urdf, axes", [("phantom_omni_2dof", "xy"), ("ur5", "pose")])
def test_state_packet_carries_the_state_bit_for_bit(urdf, axes):
    robot = load_robot(urdf, None, axes, gravity=True)
    rng = np.random.default_rng(1)
    s = robot.update(robot.integrate(robot.neutral(), rng.normal(size=robot.nv), 0.3),
                     rng.normal(size=robot.nv))  # fmt: skip
    codec = state_codec(s)
    tau_h = rng.normal(size=robot.nv)
    data = codec.pack(Packet(7, 0.25, StateMessage(s, tau_h, True, 0.5)))
    assert len(data) == codec.nbytes == codec.layout.nbytes
    packet = codec.unpack(data)
    assert (packet.seq, packet.stamp) == (7, 0.25)
    back = packet.payload.state
    for name in ("q", "v", "M", "C", "g", "x", "xdot", "J", "Jdot", "R"):
        a, b = getattr(s, name), getattr(back, name)
        assert (a is None and b is None) or np.array_equal(a, b), name
    assert back.potential_energy == s.potential_energy
    assert np.array_equal(packet.payload.tau_h, tau_h)
    assert packet.payload.clutch is True and packet.payload.energy == 0.5


@pytest.mark.parametrize("spec", ["paper", OMNI_PANDA], ids=["paper", "omni3_panda"])
def test_an_ideal_link_at_the_control_rate_gives_todays_run(spec):
    config = PairConfig.load(spec) if isinstance(spec, str) else PairConfig.from_dict(spec)
    config = config.with_overrides(duration_s=min(3.0, config.model.duration_s))
    reference = Scenario.from_config(config)
    expected = dict(summary_figures(reference.summary(reference.run())))
    scenario, split = _split_scenario(config, ChannelParams(rate_hz=config.model.control_rate_hz))
    got = dict(summary_figures(scenario.summary(scenario.run())))
    assert got.keys() == expected.keys()
    assert_same_figures(got, expected)
    stats = split.packet_stats()
    assert stats["lost"] == stats["late_dropped"] == 0 and stats["sent"] > 0


def test_without_passivity_a_long_delay_destabilises_the_paper_pair():
    config = PairConfig.load("paper").with_overrides(duration_s=4.0)
    scenario, split = _split_scenario(config, ChannelParams(delay_s=0.1))
    result = scenario.run()
    assert result.diverged is not None or split.record.W_link < 0
    assert split.record.W_link < 0  # the link generated energy


@pytest.mark.parametrize("passivity", ["tdpa", "tank"])
def test_tdpa_and_tanks_keep_the_delayed_paper_pair_stable(passivity):
    config = PairConfig.load("paper").with_overrides(duration_s=4.0)
    scenario, split = _split_scenario(config, ChannelParams(delay_s=0.1), passivity)
    books = []
    result = scenario.run(on_tick=lambda t, log: books.append(split.record))
    assert result.diverged is None
    W = np.array([r.W_link for r in books])
    H = np.array([(r.H_master, r.H_slave) for r in books])
    if passivity == "tdpa":
        assert W.min() >= -1e-9 and books[-1].E_pc > 0
        assert np.all(np.isnan(H))
    else:
        assert H.min() >= 0.0
    x = np.array([r.xE_delayed for r in books])
    assert np.abs(x).max() < 0.2  # bounded: the start error is 0.107 m


def _run_logged(passivity, channel, seed, duration=1.0, tank=None):
    config = PairConfig.load("paper").with_overrides(duration_s=duration)
    scenario, split = _split_scenario(config, channel, passivity, seed, tank)
    books = []
    result = scenario.run(on_tick=lambda t, log: books.append(split.record))
    return result, split, books


def test_same_seed_same_run_bit_for_bit_and_another_seed_another():
    channel = ChannelParams(delay_s=0.02, jitter_s=0.005, jitter="exponential", loss=0.05)
    a, split_a, _ = _run_logged("tdpa", channel, seed=3)
    b, split_b, _ = _run_logged("tdpa", channel, seed=3)
    c, split_c, _ = _run_logged("tdpa", channel, seed=4)
    assert np.array_equal(a.log.data, b.log.data)
    assert split_a.packet_stats() == split_b.packet_stats() != split_c.packet_stats()
    assert not np.array_equal(a.log.data, c.log.data)


def test_a_packet_rate_below_the_control_rate_sends_every_kth_tick():
    result, split, _ = _run_logged("none", ChannelParams(rate_hz=250.0), seed=0)
    assert split.packet_stats() == {"sent": 2 * 251, "lost": 0, "late_dropped": 0}
    assert result.diverged is None


def test_the_tanks_books_close_over_a_lossy_run():
    channel = ChannelParams(delay_s=0.03, loss=0.1)
    tank = TankParams(initial_J=0.1, max_J=1.0, desired_J=0.02, transfer_fraction=0.05)
    _, split, books = _run_logged("tank", channel, seed=2, duration=2.0, tank=tank)
    tanks = [split.master_site.passivity.tank, split.slave_site.passivity.tank]
    for tank in tanks:
        assert tank.balance_J() == pytest.approx(tank.level, abs=1e-12)
    total = sum(t.level for t in tanks)
    flows = sum(t.params.initial_J + t.stored_J - t.drawn_J for t in tanks)
    assert total == pytest.approx(flows - books[-1].E_pc, abs=1e-12)
    assert min(min(r.H_master, r.H_slave) for r in books) >= 0
    assert all(t.overflow_J == 0 for t in tanks)  # E_pc is all energy lost on the way
    assert sum(t.sent_J - t.received_J for t in tanks) > 1e-4


class _WireChannel(SimulatedChannel):
    """A simulated channel whose packets go through their bytes, as on a socket."""

    def __init__(self, params, rng, codec):
        super().__init__(params, rng)
        self.codec = codec

    def _transmit(self, t, packet):
        super()._transmit(t, self.codec.unpack(self.codec.pack(packet)))


@pytest.mark.parametrize("passivity", ["tdpa", "tank"])
def test_messages_in_process_give_the_run_their_bytes_give(passivity):
    channel = ChannelParams(delay_s=0.02, jitter_s=0.004, loss=0.05)
    direct, split_direct, _ = _run_logged(passivity, channel, seed=5)
    config = PairConfig.load("paper").with_overrides(duration_s=1.0)
    scenario, split = _split_scenario(config, channel, passivity, seed=5)
    master = scenario.master
    codecs = (
        state_codec(master.update(scenario.q1_0, np.zeros(master.nv))),
        force_codec(master.task_dim),
    )
    rngs = (np.random.default_rng(s) for s in np.random.SeedSequence(5).spawn(2))
    split.link = Link(*(_WireChannel(channel, r, c) for r, c in zip(rngs, codecs, strict=True)))
    result = scenario.run()
    assert np.array_equal(result.log.data, direct.log.data)
    assert split.packet_stats() == split_direct.packet_stats()
    assert split.packet_stats()["lost"] > 0


@pytest.mark.parametrize("controller_site", ["slave", "master"])
@pytest.mark.parametrize("passivity", ["none", "tdpa", "tank"])
def test_a_scenario_run_twice_gives_the_same_run(passivity, controller_site):
    config = PairConfig.load("paper_delayed").with_overrides(
        {"duration_s": 0.5, "link.passivity": passivity, "link.controller_site": controller_site,
         "link.jitter_ms": 3.0, "link.loss": 0.05}
    )  # fmt: skip
    scenario = Scenario.from_config(config)
    first = scenario.run()
    a, stats = first.log.data.copy(), scenario.simulator.controller.packet_stats()
    second = scenario.run()
    np.testing.assert_array_equal(second.log.data, a)  # NaN columns (no tanks) compare equal
    assert scenario.simulator.controller.packet_stats() == stats
