"""The checks of a received packet's values (teleop.link.packet_checks, docs/network.md §9).

Every packet of the shipped configs' split runs passes (the bounds never refuse what a run
does); one absurd value in an otherwise good packet is refused, by reason.
"""

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.link.packet import HEADER, Packet
from teleop.link.packet_checks import ForceChecks, StateChecks, energy_bound
from teleop.passivity.energy_tank import TankParams
from teleop.simulation import Scenario
from teleop.sites.layouts import ForceMessage, StateMessage, force_codec, state_codec
from teleop.sites.split_controller import SplitController

FAST = [
    [0.0, "start"],
    [0.5, "start"],
    [3.0, 0.02, -0.19],
    [4.0, 0.02, -0.215],
    [7.0, 0.02, -0.215],
]


def _payload(codec, packet) -> np.ndarray:
    """The payload a receiver checks: the packet's bytes as the wire holds them."""
    data = codec.pack(packet)
    return np.frombuffer(data, dtype="<f8", count=codec.size, offset=HEADER.size)


def _checks(scenario: Scenario, passivity: str):
    master = scenario.master
    states = state_codec(master.update(scenario.q1_0, np.zeros(master.nv)))
    table = scenario.config.model.link
    energy = energy_bound(passivity, TankParams().max_J if table is None else table.tank.max_J)
    limit = scenario.simulator.energy_limit_J
    return states, StateChecks(states.layout, master, energy, limit), ForceChecks(master, energy)


def _checked_split_run(config: PairConfig, passivity: str) -> tuple[int, list]:
    """Run the split loop of ``config``; (packets checked, the refused ones)."""
    scenario = Scenario.from_config(config)
    loop = scenario.simulator.controller
    assert isinstance(loop, SplitController)
    states, state_checks, force_checks = _checks(scenario, passivity)
    forces = force_codec(scenario.master.task_dim)
    seen, refused = [0], []
    for channel, codec, checks in (
        (loop.link.master_to_slave, states, state_checks),
        (loop.link.slave_to_master, forces, force_checks),
    ):
        send = channel.send

        def checked(t, packet, paced=True, send=send, codec=codec, checks=checks):
            seen[0] += 1
            reason = checks(_payload(codec, packet), packet.stamp)
            if reason is not None:
                refused.append((t, codec.kind, reason))
            return send(t, packet, paced)

        channel.send = checked
    assert scenario.run().diverged is None
    return seen[0], refused


@pytest.mark.parametrize(
    "name, changes",
    [
        ("paper", {"duration_s": 12.0, "link.delay_ms": 0.0}),
        ("paper_delayed", {"duration_s": 8.0, "link.passivity": "tdpa"}),
        ("paper_delayed", {"duration_s": 8.0, "link.passivity": "tank"}),
        ("paper_circle", {"duration_s": 8.0, "link.delay_ms": 5.0}),
        ("panda_box", {"duration_s": 4.0, "link.delay_ms": 0.0}),
        # the faster operator path of tests/test_net_sites.py: the phantom goes 0.5 rad past
        # its URDF's limits (the simulated plant has no stops)
        ("paper", {"duration_s": 7.0, "link.passivity": "tank", "operator.waypoints": FAST}),
    ],
)
def test_every_packet_of_a_shipped_split_run_passes_the_checks(name, changes):
    config = PairConfig.load(name).with_overrides(changes)
    passivity = config.model.link.passivity
    seen, refused = _checked_split_run(config, passivity)
    assert seen > 2 * config["duration_s"] * 900 and refused == []


@pytest.fixture(scope="module")
def paper():
    """The paper's scenario, its checks and a good state message, force message."""
    scenario = Scenario.from_config(PairConfig.load("paper"))
    states, state_checks, force_checks = _checks(scenario, "none")
    master = scenario.master
    s1 = master.update(scenario.q1_0 + 0.1, np.array([0.3, -0.2]))
    message = StateMessage(s1, np.array([0.05, -0.02]), False, 0.0)
    good = _payload(states, Packet(7, 1.0, message)).copy()
    force = np.array([1.5, -2.0, 0.0])  # f1 [N], energy [J]
    return states.layout.slices(), state_checks, force_checks, good, force


def test_good_packets_pass(paper):
    _, state_checks, force_checks, good, force = paper
    assert state_checks(good, 1.0) is None and force_checks(force, 1.0) is None
    assert state_checks(good, -1.0) is None  # a hello's stamp (the session tells hellos)


@pytest.mark.parametrize(
    "field, index, value, reason",
    [
        ("x", 0, np.nan, "non_finite"),  # the x1 = NaN
        ("M", 0, np.inf, "non_finite"),  # M1[0, 0] = inf
        ("x", 0, 1e300, "out_of_range"),  # x1 = 1e300
        ("x", 1, 2.0, "out_of_range"),  # 2 m away: the phantom reaches 0.44 m
        ("q", 0, 3.2, "out_of_range"),  # beyond the URDF's 2.0 rad and the margin (1.1 rad)
        ("v", 1, 25.0, "out_of_range"),  # over twice the 10 rad/s velocity limit
        ("M", 1, 0.5, "out_of_range"),  # M no longer symmetric
        ("M", 0, -1.0, "out_of_range"),  # not positive definite
        ("M", 0, 1e6, "out_of_range"),  # heavier than the arm can be
        ("J", 0, 50.0, "out_of_range"),
        ("xdot", 0, 3.0, "out_of_range"),  # not J v
        ("tau_h", 0, 1e3, "out_of_range"),  # beyond ten times the 2.2 N m effort limit
        ("clutch", 0, 0.5, "out_of_range"),
        ("energy", 0, -1.0, "out_of_range"),  # a passivity value < 0
        ("potential_energy", 0, 1e9, "out_of_range"),
    ],
)
def test_one_absurd_value_in_a_good_state_packet_is_refused(paper, field, index, value, reason):
    slices, state_checks, _, good, _ = paper
    bad = good.copy()
    bad[slices[field].start + index] = value
    assert state_checks(bad, 1.0) == reason


def test_a_state_packet_stamped_beyond_any_run_is_refused(paper):
    _, state_checks, _, good, _ = paper
    assert state_checks(good, 1e9) == "out_of_range"


@pytest.mark.parametrize(
    "force, reason",
    [
        ([np.nan, 0.0, 0.0], "non_finite"),  # the NaN force packet
        ([1e6, 0.0, 0.0], "out_of_range"),  # and its 1e6 N one
        ([0.0, -np.inf, 0.0], "non_finite"),
        ([0.0, 0.0, -0.5], "out_of_range"),  # the slave's passivity value < 0
        ([0.0, 0.0, 1e9], "out_of_range"),
    ],
)
def test_an_absurd_force_packet_is_refused(paper, force, reason):
    _, _, force_checks, _, _ = paper
    assert force_checks(np.array(force), 1.0) == reason


def test_a_tank_packet_above_the_tanks_max_is_refused():
    scenario = Scenario.from_config(PairConfig.load("paper_delayed"))
    _, _, force_checks = _checks(scenario, "tank")
    max_J = scenario.config.model.link.tank.max_J
    assert force_checks(np.array([0.0, 0.0, max_J]), 1.0) is None
    assert force_checks(np.array([0.0, 0.0, 2 * max_J]), 1.0) == "out_of_range"


def test_force_messages_round_trip_through_the_checks():
    codec = force_codec(2)
    payload = _payload(codec, Packet(0, 0.0, ForceMessage(np.array([1.0, 2.0]), 0.25)))
    scenario = Scenario.from_config(PairConfig.load("paper"))
    assert _checks(scenario, "none")[2](payload, 0.0) is None
