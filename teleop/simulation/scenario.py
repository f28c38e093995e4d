"""`Scenario`: robots, controller, environment and operator built from a pair config."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from teleop.configs.config_model import OperatorConfig, WallConfig
from teleop.configs.null_space_config import NullSpaceConfig
from teleop.configs.pair_config import PairConfig
from teleop.control import Law, NullSpaceController, ShapeGains, StandardLaw
from teleop.control.null_space_tank import NullSpaceTank
from teleop.control.secondary import (
    JointDifferenceTask,
    JointLimitTask,
    JointReferenceTask,
    ManipulabilityTask,
    SecondaryTask,
    WeightedSum,
)
from teleop.control.teleop_controller import TeleopController
from teleop.environment import CompositeEnvironment, Wall
from teleop.errors import TeleopError
from teleop.extras import require
from teleop.observer import HumanTorqueObserver
from teleop.operator import ImpedanceOperator, ReferencePath
from teleop.operator.circle_path import CirclePath
from teleop.passivity.energy_tank import TankParams
from teleop.robot.robot import Robot
from teleop.simulation.arm_loading import load_arm
from teleop.simulation.link_summary import link_summary
from teleop.simulation.resolution import default_waypoints, resolve, start_state
from teleop.simulation.simulator import RunResult, Simulator
from teleop.simulation.summary import summarize
from teleop.sites.link_from_config import split_from_config

__all__ = ["LawChoice", "Scenario", "default_waypoints"]

LawChoice = Law | Callable[[ShapeGains, NullSpaceController | None], Law]
"""A law, or a function of the scenario's shape gains and null-space controller giving one."""


@dataclass
class Scenario:
    """Everything a run needs, built from a :class:`PairConfig`.

    Attributes:
        config: The resolved config (every robot-dependent default filled in, see
            :func:`~teleop.simulation.resolution.resolve`); its ``config.toml`` repeats the run.
        master, slave: The arms.
        controller: The control step.
        simulator: The simulator.
        q1_0, q2_0: Initial joint configurations.
        settling_time_s: Start of the window of the summary's ``settled`` figures [s].
    """

    config: PairConfig
    master: Robot
    slave: Robot
    controller: TeleopController
    simulator: Simulator
    q1_0: np.ndarray
    q2_0: np.ndarray
    settling_time_s: float

    @classmethod
    def from_config(cls, config: PairConfig, law: LawChoice | None = None) -> Scenario:
        """Load the robots, resolve the config's defaults, build controller, walls, operator.

        The given config is not changed: the resolved one is :attr:`config`.

        ``law`` (``docs/control_laws.md``): a :class:`~teleop.control.Law` (e.g. a
        :class:`~teleop.control.ControlLaw` of your own), or a function of the scenario's
        :class:`ShapeGains` and null-space controller (or None) giving one, as ``StandardLaw``;
        default the standard law. A :class:`TeleopError` refuses anything else, and a law of
        your own with ``link.controller_site = "master"``.
        """
        given = config.model  # checked again: the dict may have been changed
        if given.plant == "mujoco":
            require("mujoco", 'plant = "mujoco"')
        master = load_arm(given.master, given.task.axes, "master", config.origin)
        slave = load_arm(given.slave, given.task.axes, "slave", config.origin)
        resolved = resolve(config, master, slave)
        c = resolved.model
        q1, q2 = np.asarray(c.master.q0, float), np.asarray(c.slave.q0, float)
        start = start_state(c, master, slave, q1, q2)
        m = len(start.d0.xE)
        observer = _observer(c.observer, master) if c.observer.enabled else None
        shape = ShapeGains(_vec(c.shape.kp, m), _vec(c.shape.kv, m))
        null = _null_space(c.null_space, slave, start.s2, 1.0 / c.control_rate_hz)
        controller = TeleopController(
            master,
            slave,
            start.decomposition,
            shape,
            null,
            observer if c.link is None else None,  # a split loop: at the master site
            mapping=start.mapping,
            saturate=c.saturate_torques,
            law=_law(law, shape, null, c.link is not None and c.link.controller_site == "master"),
        )
        loop = controller
        if c.link is not None:
            rate, saturate = c.control_rate_hz, c.saturate_torques
            loop = split_from_config(controller, observer, c.link, rate, saturate)
        walls, operator = _walls(c.walls), _operator(c.operator, start.s1.x)
        plants = None
        if c.plant == "mujoco":  # the walls become MuJoCo boxes (docs/mujoco.md)
            from teleop.plants.mujoco_pair import plants_from_config  # imports MuJoCo

            plants = plants_from_config(c, master, slave, operator, walls.parts if walls else [])
            walls = None
        simulator = Simulator(
            master,
            slave,
            loop,
            walls,
            operator,
            control_rate_hz=c.control_rate_hz,
            physics_rate_hz=c.physics_rate_hz,
            use_true_human_torque=not c.observer.enabled,
            energy_limit_J=c.energy_limit_J,
            integrator=c.integrator,
            plants=plants,
        )
        return cls(resolved, master, slave, controller, simulator, q1, q2, c.settling_time_s)

    def summary(self, result: RunResult) -> dict:
        """The summary figures of a run of this scenario (see :func:`summarize`)."""
        c = self.config
        null = self.controller.null_space
        figures = summarize(
            result,
            mode=c["mode"],
            control_rate_hz=c["control_rate_hz"],
            physics_rate_hz=c["physics_rate_hz"],
            settling_time_s=self.settling_time_s,
            secondary_cost=None if null is None else null.task.cost,
            limits=(self.master.limits, self.slave.limits),
            integrator=c["integrator"],
        )
        energy = figures["energy"]
        energy |= self._energy_bound(result, energy.get("W_ctrl_less_gravity_max_J"))
        arms = (c.model.master, c.model.slave)
        figures["plant"] = c["plant"]  # and the plant-only masses (model mismatch)
        figures["payload_kg"] = [arm.payload_kg for arm in arms]
        link = self.config.model.link
        if link is not None:  # two sites: the link's books (docs/delay.md)
            packets = self.simulator.controller.packet_stats()
            figures |= link_summary(result.log, link, packets, self.settling_time_s)
        return figures

    def _energy_bound(self, result: RunResult, w_ctrl_max_J: float | None) -> dict:
        """The initial shape energy and, with a null-space tank, the bound of eq. (15).

        E_shape(0) = 1/2 xE(0)^T Kp xE(0) [J]; bound W_ctrl <= H_null(0) + E_shape(0) [J]
        (W_ctrl less the gravity compensation's work, the change of E_pot), and max_t of
        W_ctrl(t) less gravity minus it (``docs/energy.md``).
        """
        first = next(result.log.chunks(rows=1), None)
        if first is None:
            return {}
        xE0 = first.block("xE")[0]
        shape0 = 0.5 * float(xE0 @ (self.controller.shape.kp * xE0))
        figures = {"shape_energy_0_J": shape0}
        null = self.controller.null_space
        if null is not None and null.tank is not None and w_ctrl_max_J is not None:
            bound = min(null.tank.params.initial_J, null.tank.params.max_J) + shape0
            figures |= {"W_ctrl_bound_J": bound, "W_ctrl_over_bound_J": w_ctrl_max_J - bound}
        return figures

    def run(self, progress=None, on_tick=None, **options) -> RunResult:
        """Simulate the config's duration from the initial configurations.

        Args:
            progress: Called with the completed fraction (see :meth:`Simulator.run`).
            on_tick: Called with (t, log) after every tick (a live view).
            **options: Further options of :meth:`Simulator.run` (e.g. ``stop``).
        """
        return self.simulator.run(
            float(self.config["duration_s"]),
            self.q1_0,
            self.q2_0,
            progress=progress,
            on_tick=on_tick,
            **options,
        )


def _law(
    choice: LawChoice | None, shape: ShapeGains, null: NullSpaceController | None, at_master: bool
) -> Law | None:
    """The controller's law of ``choice`` (None: the default), refused as in ``from_config``."""
    if choice is None:
        return None
    law = choice if isinstance(choice, Law) else choice(shape, null) if callable(choice) else None
    if not isinstance(law, Law):
        why = "pass a teleop.control.ControlLaw, a StandardLaw or a function (shape, null) -> law"
        raise TeleopError(f"law = {choice!r} gives no control law; {why}")
    if at_master and not isinstance(law, StandardLaw):
        why = 'the slave site computes the standard null-space torque; use "slave" or no [link]'
        raise TeleopError(f'law = {law!r} cannot run with link.controller_site = "master": {why}')
    return law


def _vec(value, n: int) -> np.ndarray:
    """A gain as a vector of n entries (a scalar is the same for every entry)."""
    return np.array(np.broadcast_to(np.asarray(value, dtype=float), (n,)))


def _null_space(
    section: NullSpaceConfig, slave: Robot, s2, period_s: float
) -> NullSpaceController | None:
    tasks: list[tuple[float, SecondaryTask]] = []
    theta0 = slave.angles(s2.q)
    for spec in section.tasks:
        if spec.type == "joint_difference":
            task: SecondaryTask = JointDifferenceTask(*spec.joints, slave.limits.continuous)
        elif spec.type in ("joint_reference", "joint_centering"):
            q_ref = getattr(spec, "q_ref", None)
            task = JointReferenceTask(
                theta0 if q_ref is None else np.asarray(q_ref, float),
                None if spec.weights is None else _vec(spec.weights, slave.nv),
                slave.limits.continuous,
            )
        elif spec.type == "joint_limits":
            task = JointLimitTask(slave.limits)
        else:
            task = ManipulabilityTask(slave)
        tasks.append((spec.weight, task))
    if not tasks:
        return None
    return NullSpaceController(
        WeightedSum(tasks),
        np.asarray(section.gain, float),
        np.asarray(section.damping, float),
        angles=slave.angles,
        tank=_null_tank(section, period_s),
    )


def _null_tank(section: NullSpaceConfig, period_s: float) -> NullSpaceTank | None:
    """The null-space tank of ``passivity = "tank"`` (docs/energy.md), or None."""
    if section.passivity != "tank":
        return None
    levels = (section.tank_initial_J, section.tank_low_J, section.tank_band_J, section.tank_max_J)
    return NullSpaceTank(TankParams(*levels, desired_J=0.0), period_s)  # it sends nothing


def _observer(section, master: Robot) -> HumanTorqueObserver:
    return HumanTorqueObserver(_vec(section.kf, master.nv), _vec(section.kl, master.nv))


def _walls(specs: list[WallConfig]) -> CompositeEnvironment | None:
    walls = [
        Wall([(f.point, f.normal) for f in spec.faces], spec.stiffness, spec.damping)
        for spec in specs
    ]
    return CompositeEnvironment(walls) if walls else None


def _operator(section: OperatorConfig, x1_0: np.ndarray) -> ImpedanceOperator:
    k = len(x1_0)
    if section.circle is not None:
        spec = section.circle
        path = CirclePath(x1_0, spec.radius_m, spec.frequency_hz, tuple(spec.axes), spec.ramp_s)
    elif section.csv is not None:
        path = ReferencePath.from_csv(section.csv)
        if section.origin == "start":
            path = path.shifted(x1_0)
    else:
        times = [row[0] for row in section.waypoints]
        points = [_waypoint(row[1:], x1_0, section.origin) for row in section.waypoints]
        path = ReferencePath(times, points, section.interpolation)
    return ImpedanceOperator(
        path,
        _vec(section.stiffness, k),
        _vec(section.damping, k),
        rotational_stiffness=section.rotational_stiffness or 0.0,
        rotational_damping=section.rotational_damping or 0.0,
        clutch=section.clutch,
    )


def _waypoint(values: list, x1_0: np.ndarray, origin: str) -> np.ndarray:
    if values == ["start"]:
        return x1_0.copy()
    point = np.asarray(values, dtype=float)
    return x1_0 + point if origin == "start" else point
