"""Energy packets that arrive late: each is credited once, whenever it arrives (docs/delay.md, 5).

A tank withdraws a packet's energy when the packet goes out. The channel hands its receiver only
the newest packet; one that arrives after a newer one (reordered by jitter), or that a newer one
passes before the receiver's tick, still carries energy that was never counted, and the tank
takes it when it arrives. Nothing is counted twice, duplicates included: what a tank received
is exactly what was sent, less what the channel lost and what is still in flight.
"""

import numpy as np
import pytest

import teleop.sites.link_from_config as link_from_config
from teleop.configs import PairConfig
from teleop.jit.tank_kernel import WINDOW
from teleop.link.channel import Link
from teleop.link.packet import Packet
from teleop.link.simulated_channel import ChannelParams, SimulatedChannel
from teleop.passivity.energy_tank import EnergyTank, TankInbox, TankParams
from teleop.simulation import Scenario
from teleop.sites.layouts import ForceMessage
from teleop.sites.site_passivity import passivity_layers
from teleop.sites.tank_passivity import TankMaster

DT = 1e-3


def test_the_inbox_credits_a_late_packet_once_and_rejects_what_it_has_credited():
    tank = EnergyTank(TankParams(initial_J=0.0, max_J=1.0))
    inbox = TankInbox(tank)
    assert inbox.accept(5, 0.01) and inbox.accept(3, 0.02)  # 3 arrives after 5: still credited
    assert not inbox.accept(3, 0.02) and not inbox.accept(5, 0.01)  # duplicates
    assert not inbox.accept(4, -1.0) and not inbox.accept(6, float("nan"))
    assert not inbox.accept(-1, 0.01)  # no packet
    assert inbox.accept(4, 0.04) and inbox.last_seq == 5
    assert tank.received_J == pytest.approx(0.07) and inbox.rejected == 5
    assert tank.level == pytest.approx(0.07)


def test_a_packet_later_than_the_inbox_window_is_rejected_and_its_energy_lost():
    tank = EnergyTank(TankParams(initial_J=0.0))
    inbox = TankInbox(tank)
    assert inbox.accept(WINDOW + 2, 0.01)  # takes the slot of packet 2
    assert not inbox.accept(2, 0.03)  # it cannot tell 2 from a packet credited before: lost
    assert inbox.accept(3, 0.02)  # a slot no newer packet took: still credited
    assert tank.received_J == pytest.approx(0.03)


class _Listed(SimulatedChannel):
    """A simulated channel that lists the packets handed out and passed over."""

    def __init__(self, params: ChannelParams, seed: int):
        super().__init__(params, np.random.default_rng(seed))
        self.passed: list[int] = []
        self.passed_over = lambda packet: self.passed.append(packet.seq)


def test_the_channel_passes_over_late_and_overtaken_packets_not_its_newest():
    ch = _Listed(ChannelParams(delay_s=0.02, jitter_s=0.01), seed=3)
    handed, arrived = set(), 0
    for k in range(3000):
        ch.send(k * DT, Packet(k, k * DT, ForceMessage(np.zeros(2), 0.0)))
        if k % 3 == 0:  # a receiver at a third of the rate: newer packets pass older ones
            p = ch.receive(k * DT)
            if p is not None:
                handed.add(p.seq)
            arrived = ch.delivered + ch.late_dropped
    assert len(ch.passed) == len(set(ch.passed)) == arrived - len(handed)
    assert not handed & set(ch.passed) and ch.late_dropped > 0
    assert len(ch.passed) > ch.late_dropped  # some passed over arrived in order


def test_a_tank_credits_what_its_channel_passes_over_once():
    ch = SimulatedChannel(ChannelParams(delay_s=0.01, jitter_s=0.005), np.random.default_rng(1))
    master = TankMaster(TankParams(initial_J=0.0))
    master.listen(ch)
    for k in (4, 2, 3, 3):  # all arrive at once: 4 is the newest, 2, 3 and the second 3 not
        ch.send(0.0, Packet(k, 0.0, ForceMessage(np.zeros(2), 0.001 * k)))
    assert ch.receive(1.0).seq == 4
    assert master.tank.received_J == pytest.approx(0.005)  # 2 and 3 once; 4 at the tick
    assert master.inbox.rejected == 1


def test_a_layer_without_a_tank_takes_no_packets_off_the_channel():
    ch = SimulatedChannel(ChannelParams(), np.random.default_rng(0))
    for layer in passivity_layers("tdpa") + passivity_layers("none"):
        TankMaster().listen(ch)  # a link built again with another layer
        layer.listen(ch)
        assert ch.passed_over is None


class _Ledger(SimulatedChannel):
    """A simulated channel that books each packet's energy [J] by sequence number.

    ``duplicate``: every packet whose seq is a multiple of it goes on the wire twice (each copy
    with its own delay and loss draw).
    """

    def __init__(self, params: ChannelParams, rng, duplicate: int):
        self.duplicate = duplicate
        super().__init__(params, rng)

    def reset(self) -> None:
        super().reset()
        self.sent_J: dict[int, float] = {}
        self.copies_lost: dict[int, int] = {}
        self.arrived_J: dict[int, float] = {}
        self.arrivals = 0

    def _transmit(self, t: float, packet: Packet) -> None:
        copies = 2 if packet.seq % self.duplicate == 0 else 1
        self.sent_J[packet.seq] = packet.payload.energy
        for _ in range(copies):
            lost = self.lost
            super()._transmit(t, packet)
            self.copies_lost[packet.seq] = self.copies_lost.get(packet.seq, 0) + self.lost - lost
        if self.copies_lost[packet.seq] == copies:
            self.copies_lost[packet.seq] = -1  # every copy lost: the packet is truly lost

    def _arrivals(self, t: float) -> list[Packet]:
        out = super()._arrivals(t)
        self.arrivals += len(out)
        for packet in out:
            self.arrived_J[packet.seq] = packet.payload.energy
        return out


def _ledger_run(monkeypatch, controller_site: str):
    """paper_delayed, 2 x 20 ms with 5 ms jitter (it reorders) and 5 % loss, tanks streaming."""

    def ledger_link(m2s: ChannelParams, s2m: ChannelParams, seed: int = 0) -> Link:
        rngs = [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(2)]
        return Link(_Ledger(m2s, rngs[0], 7), _Ledger(s2m, rngs[1], 5))

    monkeypatch.setattr(link_from_config, "simulated_link", ledger_link)
    overrides = {
        "duration_s": 1.5, "link.passivity": "tank", "link.controller_site": controller_site,
        "link.delay_ms": 20.0, "link.jitter_ms": 5.0, "link.loss": 0.05,
        "link.tank.desired_J": 0.002,  # below the start level: both tanks send all the time
    }  # fmt: skip
    scenario = Scenario.from_config(PairConfig.load("paper_delayed").with_overrides(overrides))
    result = scenario.run()
    return result, scenario.simulator.controller


@pytest.mark.parametrize("controller_site", ["slave", "master"])
def test_a_tank_receives_what_was_sent_less_what_was_lost_over_a_reordering_link(
    monkeypatch, controller_site
):
    result, split = _ledger_run(monkeypatch, controller_site)
    assert result.diverged is None
    sites = (split.master_site, split.slave_site)
    incoming = (split.link.slave_to_master, split.link.master_to_slave)  # master's, slave's
    for i, ch in enumerate(incoming):
        sender, receiver = sites[1 - i].passivity.tank, sites[i].passivity.tank
        sent = sum(ch.sent_J.values())
        lost = sum(e for seq, e in ch.sent_J.items() if ch.copies_lost[seq] == -1)
        flying = sum(e for seq, e in ch.sent_J.items() if seq not in ch.arrived_J) - lost
        late = ch.stats().late_dropped
        assert sender.sent_J == pytest.approx(sent, rel=1e-12) and sent > 1e-3  # [J]
        assert late > 0.2 * len(ch.sent_J)  # the jitter reorders (and the copies come late)
        assert ch.arrivals > len(ch.arrived_J)  # some packets arrived twice
        assert lost > 0 and flying >= 0
        # every packet that arrived, counted once; nothing else
        assert receiver.received_J == pytest.approx(sum(ch.arrived_J.values()), rel=1e-12)
        assert receiver.received_J == pytest.approx(sent - lost - flying, rel=1e-12)
        assert receiver.received_J > 0.8 * sent  # the newest packets alone carry far less
    for column in ("H_master", "H_slave"):
        assert result.log.block(column).min() >= 0.0
    tanks = [s.passivity.tank for s in sites]
    for tank in tanks:
        assert tank.balance_J() == pytest.approx(tank.level, abs=1e-12)
