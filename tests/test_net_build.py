"""The UDP sites are built from the config's [link] table (loopback endpoint, no traffic)."""

import argparse

import pytest

from teleop.cli.site_link_flags import net_params
from teleop.configs import PairConfig
from teleop.net.build import NetParams, site_loop
from teleop.net.udp_channel import UdpEndpoint
from teleop.simulation import Scenario


@pytest.mark.parametrize("role", ["master", "slave"])
def test_a_sites_tank_takes_the_link_tables_levels(role):
    config = PairConfig.load("paper_delayed").with_overrides(
        {"link.passivity": "tank", "link.tank.initial_J": 0.002, "link.tank.drain_time_s": 0.5}
    )
    endpoint = UdpEndpoint(0, None, "127.0.0.1")
    try:
        loop = site_loop(role, Scenario.from_config(config), endpoint, NetParams(passivity="tank"))
        params = loop.site.passivity.tank.params
        assert (params.initial_J, params.drain_time_s) == (0.002, 0.5)
    finally:
        endpoint.close()


def _flags(**given) -> argparse.Namespace:
    names = ("delay_ms", "jitter_ms", "loss", "jitter", "seed", "passivity")
    watchdog = {"watchdog_ms": 50.0, "fade_ms": 20.0, "connect_timeout": 10.0, "peer_timeout": 2.0}
    return argparse.Namespace(**(dict.fromkeys(names) | watchdog | given))


def test_a_sites_link_takes_the_tables_burst_loss_and_packet_rate():
    link = {"link.burst_loss": {"enter": 0.02, "leave": 0.4}, "link.rate_hz": 250.0}
    config = PairConfig.load("paper_delayed").with_overrides(link)
    net = net_params(_flags(loss=[0.01]), config.model.link, 1000.0)
    for params in (net.master_to_slave, net.slave_to_master):
        assert (params.burst_enter, params.burst_leave, params.loss) == (0.02, 0.4, 0.01)
    assert net.rate_hz == 250.0
    assert net.block()["burst_loss"] == {"enter": 0.02, "leave": 0.4}
    assert net_params(_flags(), config.model.link, 250.0).rate_hz is None  # the control rate
    for role in ("master", "slave"):
        endpoint = UdpEndpoint(0, None, "127.0.0.1")
        try:
            loop = site_loop(role, Scenario.from_config(config), endpoint, net)
            sending = loop.outgoing
            assert sending.rate_hz == 250.0 and sending.params.burst_enter == 0.0
            assert loop.incoming.params.burst_enter == 0.02  # the impairment it receives
        finally:
            endpoint.close()
