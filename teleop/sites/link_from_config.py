"""The simulated link and the passivity parameters of a ``[link]`` table."""

from __future__ import annotations

import math

from teleop.configs.link_config import LinkConfig
from teleop.control.teleop_controller import TeleopController
from teleop.errors import ConfigError
from teleop.link.channel import Link
from teleop.link.simulated_channel import ChannelParams, simulated_link
from teleop.observer.human_torque_observer import HumanTorqueObserver
from teleop.passivity.energy_tank import TankParams
from teleop.passivity.tdpa import TdpaParams
from teleop.sites.build import build_split
from teleop.sites.master_controlled import MasterControlledSplit
from teleop.sites.split_controller import SplitController


def channel_params(cfg: LinkConfig, index: int, control_rate_hz: float) -> ChannelParams:
    """One direction's channel (index 0: master -> slave, 1: slave -> master), in SI units.

    At the control rate (no ``rate_hz``, or the control rate) a packet goes out every tick.
    """
    burst = cfg.burst_loss
    return ChannelParams(
        delay_s=1e-3 * cfg.direction("delay_ms", index),
        jitter_s=1e-3 * cfg.direction("jitter_ms", index),
        jitter=cfg.jitter,
        loss=cfg.direction("loss", index),
        burst_enter=0.0 if burst is None else burst.enter,
        burst_leave=1.0 if burst is None else burst.leave,
        rate_hz=None if cfg.rate_hz in (None, control_rate_hz) else cfg.rate_hz,
    )


def link_from_config(cfg: LinkConfig, control_rate_hz: float) -> Link:
    """The two simulated channels of the table, seeded by its ``seed``."""
    return simulated_link(
        channel_params(cfg, 0, control_rate_hz), channel_params(cfg, 1, control_rate_hz), cfg.seed
    )


def tank_params(cfg: LinkConfig) -> TankParams:
    """The table's tank levels."""
    return TankParams(**cfg.tank.model_dump())


def tdpa_params(cfg: LinkConfig) -> TdpaParams:
    """The table's TDPA clamps."""
    values = cfg.tdpa.model_dump()
    values["damping_max"] = math.inf if values["damping_max"] is None else values["damping_max"]
    return TdpaParams(**values)


def split_from_config(
    controller: TeleopController,
    observer: HumanTorqueObserver | None,
    cfg: LinkConfig,
    control_rate_hz: float,
    saturate: bool,
) -> SplitController | MasterControlledSplit:
    """The two sites of the table around ``controller`` (built without an observer).

    The controller runs at the table's ``controller_site`` (:func:`build_split`).
    """
    link = link_from_config(cfg, control_rate_hz)
    tdpa, tank = tdpa_params(cfg), tank_params(cfg)
    every = site_periods(cfg, control_rate_hz)
    return build_split(
        controller, observer, link, cfg.passivity, tdpa, tank, saturate, cfg.controller_site,
        every,
    )  # fmt: skip


RATE_TOLERANCE = 1e-6
"""Relative distance of a site's rate from a divisor of the run's rate taken as that divisor."""


def site_periods(cfg: LinkConfig, control_rate_hz: float) -> tuple[int, int]:
    """(master, slave) control period of each site [ticks]: the run's rate over the site's.

    A rate within a relative :data:`RATE_TOLERANCE` of ``control_rate_hz / n`` is that divisor
    (333.3333 for 1000 / 3): the site runs every ``n`` ticks, at exactly the divisor.

    Raises:
        ConfigError: A site's rate is not a whole divisor of the run's control rate (the
            message lists divisors printed so that each is accepted as given).
    """
    periods = []
    for site in ("master", "slave"):
        rate = getattr(cfg, f"{site}_control_rate_hz")
        ratio = 1.0 if rate is None else control_rate_hz / rate
        period = max(round(ratio), 1)
        if abs(ratio - period) > RATE_TOLERANCE * period:
            divisors = [control_rate_hz / n for n in range(1, 6)]
            raise ConfigError(
                f"link.{site}_control_rate_hz = {rate:g} must divide control_rate_hz = "
                f"{control_rate_hz:g}; use one of {', '.join(f'{d:.7g}' for d in divisors)}, ..."
            )
        periods.append(period)
    return periods[0], periods[1]
