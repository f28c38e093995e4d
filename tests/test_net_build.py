"""The UDP sites are built from the config's [link] table (loopback endpoint, no traffic)."""

import pytest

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
