"""`Scenario`: robots, controller, environment and operator built from a pair config."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from teleop.configs.pair_config import PairConfig
from teleop.control import LockedController, NullSpaceController, ShapeController
from teleop.control.secondary import (
    JointDifferenceTask,
    JointLimitTask,
    JointReferenceTask,
    ManipulabilityTask,
    SecondaryTask,
    WeightedSum,
)
from teleop.control.teleop_controller import TeleopController
from teleop.decomposition import PassiveDecomposition
from teleop.environment import CompositeEnvironment, Wall
from teleop.errors import ConfigError, DimensionError
from teleop.observer import HumanTorqueObserver
from teleop.operator import ImpedanceOperator, ReferencePath
from teleop.robot.loading import load_robot
from teleop.robot.robot import Robot
from teleop.simulation.simulator import RunResult, Simulator


@dataclass
class Scenario:
    """Everything a run needs, built from a :class:`PairConfig`.

    Attributes:
        config: The resolved config.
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
    def from_config(cls, config: PairConfig) -> Scenario:
        """Load the robots and build controller, walls and operator."""
        c = config.data
        axes = c["task"]["axes"]
        master = load_robot(
            c["master"]["urdf"], c["master"]["frame"], axes, gravity=c["master"]["gravity"]
        )
        slave = load_robot(
            c["slave"]["urdf"], c["slave"]["frame"], axes, gravity=c["slave"]["gravity"]
        )
        q1 = _initial_q(master, c["master"]["q0"], "master")
        q2 = _initial_q(slave, c["slave"]["q0"], "slave")
        controller = TeleopController(
            master,
            slave,
            PassiveDecomposition(c["mode"]),
            ShapeController(
                _vec(c["shape"]["kp"], master.task_dim, "shape.kp"),
                _vec(c["shape"]["kv"], master.task_dim, "shape.kv"),
            ),
            LockedController(),
            _null_space(c["null_space"], slave),
            _observer(c, master),
        )
        simulator = Simulator(
            master,
            slave,
            controller,
            _walls(c["walls"], master.task_dim),
            _operator(c["operator"], master.task_position(q1)),
            control_rate_hz=float(c["control_rate_hz"]),
            physics_rate_hz=float(c["physics_rate_hz"]),
            use_true_human_torque=not c["observer"]["enabled"],
            energy_limit_J=float(c["energy_limit_J"]),
        )
        settling = c["settling_time_s"]
        settling = 0.25 * float(c["duration_s"]) if settling is None else float(settling)
        return cls(config, master, slave, controller, simulator, q1, q2, settling)

    def run(self, progress=None) -> RunResult:
        """Simulate the config's duration from the initial configurations."""
        return self.simulator.run(
            float(self.config["duration_s"]), self.q1_0, self.q2_0, progress=progress
        )


def _vec(value, n: int, name: str) -> np.ndarray:
    arr = (
        np.broadcast_to(np.asarray(value, dtype=float), (n,))
        if np.ndim(value) == 0
        else np.asarray(value, dtype=float)
    )
    if arr.shape != (n,):
        raise DimensionError(f"{name} has {arr.size} entries, expected {n}")
    return np.array(arr)


def _initial_q(robot: Robot, q0, which: str) -> np.ndarray:
    q = robot.reference_q.copy() if q0 is None else np.asarray(q0, dtype=float)
    if q.shape != (robot.nq,):
        raise DimensionError(
            f"{which}.q0 has {q.size} entries, expected nq = {robot.nq} for {robot.name!r}"
        )
    outside = robot.limits.violation(q)
    if np.any(outside):
        k = int(np.argmax(outside))
        raise ConfigError(
            f"{which}.q0[{k}] = {q[k]:.4g} is outside the joint limits "
            f"[{robot.limits.lower[k]:.4g}, {robot.limits.upper[k]:.4g}]"
        )
    return q


def _null_space(section: dict, slave: Robot) -> NullSpaceController | None:
    tasks: list[tuple[float, SecondaryTask]] = []
    for spec in section["tasks"]:
        kind, weight = spec["type"], float(spec.get("weight", 1.0))
        if kind == "joint_difference":
            i, j = spec.get("joints", [1, 2])
            task: SecondaryTask = JointDifferenceTask(int(i), int(j))
        elif kind == "joint_reference":
            q_ref = spec.get("q_ref", slave.reference_q)
            task = JointReferenceTask(
                _vec(q_ref, slave.nv, "joint_reference.q_ref"), spec.get("weights")
            )
        elif kind == "joint_limits":
            task = JointLimitTask(slave.limits)
        else:
            task = ManipulabilityTask(slave)
        tasks.append((weight, task))
    if not tasks:
        return None
    return NullSpaceController(WeightedSum(tasks), section["gain"], section["damping"])


def _observer(c: dict, master: Robot) -> HumanTorqueObserver | None:
    if not c["observer"]["enabled"]:
        return None
    return HumanTorqueObserver(
        _vec(c["observer"]["kf"], master.nv, "observer.kf"),
        _vec(c["observer"]["kl"], master.nv, "observer.kl"),
    )


def _walls(specs: list, m: int) -> CompositeEnvironment | None:
    walls = []
    for k, spec in enumerate(specs):
        faces = [(f["point"], f["normal"]) for f in spec["faces"]]
        wall = Wall(faces, spec["stiffness"], spec.get("damping", 0.0))
        if wall.dim != m:
            raise DimensionError(f"walls[{k}] lives in {wall.dim}-D, the task space is {m}-D")
        walls.append(wall)
    return CompositeEnvironment(walls) if walls else None


def _operator(section: dict, x1_0: np.ndarray) -> ImpedanceOperator:
    m = len(x1_0)
    if section["csv"] is not None:
        path = ReferencePath.from_csv(section["csv"])
    elif section["waypoints"]:
        times, points = [], []
        for row in section["waypoints"]:
            times.append(float(row[0]))
            points.append(_waypoint(row[1:], x1_0, section["origin"]))
        path = ReferencePath(times, points, section["interpolation"])
    else:
        path = ReferencePath([0.0], [x1_0 if section["origin"] == "absolute" else np.zeros(m)])
    if section["origin"] == "start" and section["csv"] is not None:
        path = path.shifted(x1_0)
    if path.dim != m:
        raise DimensionError(f"operator path points are {path.dim}-D, the task space is {m}-D")
    return ImpedanceOperator(
        path,
        _vec(section["stiffness"], m, "operator.stiffness"),
        _vec(section["damping"], m, "operator.damping"),
    )


def _waypoint(values: list, x1_0: np.ndarray, origin: str) -> np.ndarray:
    if values == ["start"]:
        return x1_0.copy()
    point = np.asarray(values, dtype=float)
    if origin == "start":
        return x1_0 + point
    if origin == "absolute":
        return point
    raise ConfigError(f"operator.origin {origin!r} is not known; use 'start' or 'absolute'")
