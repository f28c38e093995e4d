"""`SplitLoop`: the one split tick, wherever the controller runs (its books and site rates)."""

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.link import ChannelParams, simulated_link
from teleop.simulation import Scenario
from teleop.sites import MasterControlledSplit, SplitController, SplitLoop

RATES = {
    "every_tick": {},
    "slave_site_at_250_Hz": {"slave_control_rate_hz": 250.0},
    "master_site_at_500_Hz": {"master_control_rate_hz": 500.0},
}
PORTS = {  # controller_at -> (its step's held force, its used velocity, the other's force)
    0: ("f2_held", "xdot2_used", "f2"),
    1: ("f1_held", "xdot1_used", "f1"),
}


def _scenario(controller_site: str, passivity: str = "tdpa", duration: float = 0.3, **link):
    over = {"duration_s": duration, "link.controller_site": controller_site,
            "link.passivity": passivity, **{f"link.{k}": v for k, v in link.items()}}  # fmt: skip
    return Scenario.from_config(PairConfig.load("paper_delayed").with_overrides(over))


def _spy(loop: SplitLoop) -> list[dict]:
    """Per tick: the controller site's step, the other site's action and velocity, W_link."""
    ticks: list[dict] = []
    site_c, site_o = loop.sites[loop.controller_at], loop.sites[1 - loop.controller_at]
    control, act, tick = site_c.control, site_o.act, loop.control

    def controlled(*args):
        ticks[-1]["step"] = control(*args)
        return ticks[-1]["step"]

    def acted(s, packet, dt):
        ticks[-1]["act"] = (act(s, packet, dt), s.xdot.copy())
        return ticks[-1]["act"][0]

    def ticked(*args, **kwargs):
        ticks.append({})
        out = tick(*args, **kwargs)
        ticks[-1]["W"] = loop.record.W_link
        return out

    site_c.control, site_o.act, loop.control = controlled, acted, ticked
    return ticks


@pytest.mark.parametrize(
    "controller_site, kind", [("slave", SplitController), ("master", MasterControlledSplit)]
)
def test_the_controller_is_the_one_of_the_site_that_runs_it(controller_site, kind):
    loop = _scenario(controller_site).simulator.controller
    assert isinstance(loop, kind) and isinstance(loop, SplitLoop)
    site = loop.master_site if controller_site == "master" else loop.slave_site
    assert loop.sites[loop.controller_at] is site
    assert loop.controller is site.controller
    assert loop.null_space is site.controller.null_space
    assert loop.energy_columns() == site.controller.energy_columns()


@pytest.mark.parametrize("rates", sorted(RATES))
@pytest.mark.parametrize("controller_site", ["slave", "master"])
def test_w_link_books_each_ports_power_over_its_own_period_at_its_own_ticks(controller_site, rates):
    scenario = _scenario(controller_site, **RATES[rates])
    loop = scenario.simulator.controller
    ticks = _spy(loop)
    scenario.run()
    c, o = loop.controller_at, 1 - loop.controller_at
    period = np.array(loop.every) * scenario.simulator.control_dt  # [s]
    held, used, force = PORTS[c]
    W, scale = 0.0, 0.0  # [J]: the books summed here, and the size of what was summed
    for k, tick in enumerate(ticks):
        assert ("step" in tick) == (k % loop.every[c] == 0), k  # each site acts at its ticks
        assert ("act" in tick) == (k % loop.every[o] == 0), k
        ports = []  # (force [N], velocity [m/s], period [s]) of each port that acted
        if "step" in tick:
            step = tick["step"]
            ports.append((getattr(step, held), getattr(step, used), period[c]))
        if "act" in tick:
            act, xdot = tick["act"]
            ports.append((-getattr(act, force), xdot, period[o]))
        W += sum(np.dot(f, v) * h for f, v, h in ports)
        scale += sum(np.dot(np.abs(f), np.abs(v)) * h for f, v, h in ports)
        assert abs(tick["W"] - W) <= 1e-12 * scale + 1e-300, (k, tick["W"], W)
    assert len(ticks) > 250 and scale > 1e-6  # the ports did work: the books are not all zero


@pytest.mark.parametrize("controller_site", ["slave", "master"])
def test_a_link_set_on_the_loop_carries_the_next_run_at_each_sites_rate(controller_site):
    scenario = _scenario(controller_site, duration=0.05, slave_control_rate_hz=250.0)
    loop = scenario.simulator.controller
    old, channel = loop.link, ChannelParams(delay_s=0.004)
    loop.link = simulated_link(channel, channel, seed=1)
    ticks = len(scenario.run().log.block("t"))
    assert [c.stats().sent for c in old] == [0, 0]
    # master -> slave at every tick, slave -> master at every 4th (the slave site at 250 Hz)
    assert [c.stats().sent for c in loop.link] == [ticks, (ticks + 3) // 4]
    assert ticks > 40


@pytest.mark.parametrize("controller_site", ["slave", "master"])
def test_a_link_set_on_the_loop_is_the_one_its_tanks_listen_to(controller_site):
    loop = _scenario(controller_site, passivity="tank", duration=0.05).simulator.controller
    old = loop.link
    assert all(c.passed_over is not None for c in old)  # built listening
    loop.link = simulated_link(ChannelParams(delay_s=0.004), ChannelParams(delay_s=0.004), seed=1)
    assert all(c.passed_over is None for c in old)
    # each site's tank credits what the channel it receives on passes over
    for i, site in enumerate(loop.sites):
        assert loop.link[1 - i].passed_over.__self__ is site.passivity
