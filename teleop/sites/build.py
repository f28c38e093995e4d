"""Build the split loop from a controller, the master's observer and a link."""

from __future__ import annotations

import numpy as np

from teleop.control.teleop_controller import TeleopController
from teleop.errors import ConfigError
from teleop.link.channel import Link
from teleop.observer.human_torque_observer import HumanTorqueObserver
from teleop.passivity.energy_tank import TankParams
from teleop.passivity.tdpa import TdpaParams
from teleop.sites.commanded_slave_site import CommandedSlaveSite
from teleop.sites.controller_master_site import ControllerMasterSite
from teleop.sites.master_controlled import MasterControlledSplit
from teleop.sites.master_site import MasterSite
from teleop.sites.site_passivity import passivity_layers
from teleop.sites.slave_site import SlaveSite
from teleop.sites.split_controller import SplitController


def build_split(
    controller: TeleopController,
    observer: HumanTorqueObserver | None,
    link: Link,
    passivity: str = "none",
    tdpa: TdpaParams | None = None,
    tank: TankParams | None = None,
    saturate: bool = True,
) -> SplitController:
    """The master site (``controller.master``, ``observer``) and the slave site (``controller``).

    Args:
        controller: The decomposed controller; it must have no observer of its own.
        observer: The human-torque observer, run at the master site (None: true torque).
        link: The two channels.
        passivity: ``"none"``, ``"tdpa"`` or ``"tank"``.
        tdpa: TDPA clamps (defaults when None).
        tank: Tank levels (defaults when None).
        saturate: Clip the master's torque to its effort limits at the master site.
    """
    master = controller.master
    limit = np.asarray(master.limits.effort, float) if saturate else None
    layer_m, layer_s = passivity_layers(passivity, tdpa, tank)
    return SplitController(
        MasterSite(master, observer, layer_m, limit),
        SlaveSite(controller, layer_s),
        link,
    )


def build_master_controlled(
    controller: TeleopController,
    observer: HumanTorqueObserver | None,
    link: Link,
    passivity: str = "none",
    tdpa: TdpaParams | None = None,
    tank: TankParams | None = None,
    saturate: bool = True,
) -> MasterControlledSplit:
    """The controller at the master site (with ``observer``), a commanded slave site.

    The passivity layers change sides with the port: the slave site is the impedance side
    (``passivity_layers``' master layer), the controller site the admittance side.
    Arguments as :func:`build_split`; ``saturate``: the slave site clips its torque too.

    Raises:
        ConfigError: The controller's null-space controller has a tank (its books live at
            the controller, the slave site computes the null-space torque).
    """
    null = controller.null_space
    if null is not None and null.tank is not None:
        raise ConfigError(
            'link.controller_site = "master" cannot guard the null space with a tank '
            '(null_space.passivity = "tank"): the slave site computes the null-space torque; '
            'use link.controller_site = "slave" or null_space.passivity = "none"'
        )
    master, slave = controller.master, controller.slave
    limits = None
    if saturate:
        limits = tuple(np.asarray(arm.limits.effort, float) for arm in (master, slave))
    impedance, admittance = passivity_layers(passivity, tdpa, tank)
    return MasterControlledSplit(
        ControllerMasterSite(controller, observer, admittance, limits),
        CommandedSlaveSite(
            slave, null, controller.decomposition, impedance, None if limits is None else limits[1]
        ),
        link,
    )
