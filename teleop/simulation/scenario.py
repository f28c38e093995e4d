"""`Scenario`: robots, controller, environment and operator built from a pair config."""

from __future__ import annotations

import copy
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
from teleop.mapping import WorkspaceMapping
from teleop.observer import HumanTorqueObserver
from teleop.operator import ImpedanceOperator, ReferencePath
from teleop.robot.initial_configuration import initial_configuration
from teleop.robot.loading import load_robot
from teleop.robot.robot import Robot
from teleop.simulation.simulator import RunResult, Simulator
from teleop.simulation.summary import summarize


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
        """Load the robots and build mapping, controller, walls and operator.

        Gains left out of the config are computed here, at the initial state, and written
        into the scenario's resolved config (so its ``config.toml`` shows them):

        * shape: Kp = w^2 diag(M_E), Kv = 2 zeta w diag(M_E) (``shape.natural_frequency_hz``,
          ``shape.damping_ratio``), isotropic over the rotation axes of a pose;
        * null space: K = w^2 diag(M2), D = 2 zeta w diag(M2) on the joints;
        * operator: K_h = w^2 diag(M_L), D_h = 2 zeta w diag(M_L), the hand's own impedance
          against the locked inertia it moves.
        """
        c = copy.deepcopy(config.data)
        axes = c["task"]["axes"]
        master, slave = _arm(c["master"], axes), _arm(c["slave"], axes)
        _check_pair(master, slave)
        q1 = _initial_q(master, c["master"], "master")
        q2 = _initial_q(slave, c["slave"], "slave")
        mp = c["mapping"]
        mapping = WorkspaceMapping(
            master.task, mp["scale"], mp["rotation_rpy"], mp["offset"], mp["anchoring"]
        )
        decomposition = PassiveDecomposition(c["mode"], float(c["singular_threshold"]))
        s1, s2 = master.update(q1), slave.update(q2)
        mapping.start(s1, s2)
        d0 = decomposition.decompose(mapping.apply(s1), s2)
        controller = TeleopController(
            master,
            slave,
            decomposition,
            _shape(c["shape"], d0, master.task.is_pose),
            LockedController(),
            _null_space(c["null_space"], slave, s2),
            _observer(c, master),
            mapping=mapping,
            saturate=bool(c["saturate_torques"]),
        )
        k = len(master.task.position_rows)
        simulator = Simulator(
            master,
            slave,
            controller,
            _walls(c["walls"], k),
            _operator(c["operator"], s1, d0, float(c["duration_s"]), master.task.is_pose),
            control_rate_hz=float(c["control_rate_hz"]),
            physics_rate_hz=float(c["physics_rate_hz"]),
            use_true_human_torque=not c["observer"]["enabled"],
            energy_limit_J=float(c["energy_limit_J"]),
            integrator=str(c["integrator"]),
        )
        settling = c["settling_time_s"]
        settling = 0.25 * float(c["duration_s"]) if settling is None else float(settling)
        resolved = PairConfig(c, config.source)
        return cls(resolved, master, slave, controller, simulator, q1, q2, settling)

    def summary(self, result: RunResult) -> dict:
        """The summary figures of a run of this scenario (see :func:`summarize`)."""
        c = self.config
        null = self.controller.null_space
        return summarize(
            result,
            mode=c["mode"],
            control_rate_hz=c["control_rate_hz"],
            physics_rate_hz=c["physics_rate_hz"],
            settling_time_s=self.settling_time_s,
            secondary_cost=None if null is None else null.task.cost,
            limits=(self.master.limits, self.slave.limits),
            integrator=c["integrator"],
        )

    def run(self, progress=None, on_tick=None) -> RunResult:
        """Simulate the config's duration from the initial configurations."""
        return self.simulator.run(
            float(self.config["duration_s"]),
            self.q1_0,
            self.q2_0,
            progress=progress,
            on_tick=on_tick,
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


def _arm(section: dict, axes: str) -> Robot:
    return load_robot(
        section["urdf"],
        section["frame"],
        axes,
        gravity=section["gravity"],
        locked_joints=section["locked_joints"],
    )


def _check_pair(master: Robot, slave: Robot) -> None:
    m = master.task_dim
    if master.nv != m:
        raise DimensionError(
            f"master {master.name!r} has n1 = {master.nv} joints but the task "
            f"{master.task.spec!r} has dimension {m}: the master must be square in the task "
            f"space (n1 = task dimension); choose a task of dimension {master.nv} or another arm"
        )
    if slave.nv < m:
        raise DimensionError(
            f"slave {slave.name!r} has n2 = {slave.nv} joints, fewer than the task "
            f"{slave.task.spec!r} needs ({m}); choose a smaller task or another arm"
        )


def _initial_q(robot: Robot, section: dict, which: str) -> np.ndarray:
    q0 = section["q0"]
    if q0 is None:
        q = initial_configuration(robot)
    else:
        q = np.asarray(q0, dtype=float)
        if q.shape == (robot.nv,) and robot.nq != robot.nv:
            q = robot.configuration(q)  # joint angles of an arm with continuous joints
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
    section["q0"] = q.tolist()
    return q


def _frequency_gains(section: dict, inertia_diag: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """w^2 I and 2 zeta w I for the section's natural frequency [Hz] and damping ratio."""
    w = 2 * np.pi * float(section["natural_frequency_hz"])
    return w**2 * inertia_diag, 2 * float(section["damping_ratio"]) * w * inertia_diag


def _shape(section: dict, d0, pose: bool) -> ShapeController:
    m = len(d0.xE)
    if section["kp"] is None or section["kv"] is None:
        diag = np.diag(d0.M_E).copy()
        if pose:  # an isotropic rotational spring keeps the log-map potential exact
            diag[3:] = diag[3:].mean()
        kp, kv = _frequency_gains(section, diag)
        section["kp"] = kp.tolist() if section["kp"] is None else section["kp"]
        section["kv"] = kv.tolist() if section["kv"] is None else section["kv"]
    return ShapeController(_vec(section["kp"], m, "shape.kp"), _vec(section["kv"], m, "shape.kv"))


def _null_space(section: dict, slave: Robot, s2) -> NullSpaceController | None:
    tasks: list[tuple[float, SecondaryTask]] = []
    theta0 = slave.angles(s2.q)
    for spec in section["tasks"]:
        kind, weight = spec["type"], float(spec.get("weight", 1.0))
        if kind == "joint_difference":
            i, j = spec.get("joints", [1, 2])
            task: SecondaryTask = JointDifferenceTask(int(i), int(j))
        elif kind in ("joint_reference", "joint_centering"):
            q_ref = spec.get("q_ref", theta0) if kind == "joint_reference" else theta0
            weights = spec.get("weights")
            task = JointReferenceTask(
                _vec(q_ref, slave.nv, f"{kind}.q_ref"),
                None if weights is None else _vec(weights, slave.nv, kind),
            )
        elif kind == "joint_limits":
            task = JointLimitTask(slave.limits)
        else:
            task = ManipulabilityTask(slave)
        tasks.append((weight, task))
    if not tasks:
        return None
    if section["gain"] is None or section["damping"] is None:
        gain, damping = _frequency_gains(section, np.diag(s2.M).copy())
        section["gain"] = gain.tolist() if section["gain"] is None else section["gain"]
        section["damping"] = damping.tolist() if section["damping"] is None else section["damping"]
    return NullSpaceController(
        WeightedSum(tasks),
        np.asarray(section["gain"], float),
        np.asarray(section["damping"], float),
        angles=slave.angles,
    )


def _observer(c: dict, master: Robot) -> HumanTorqueObserver | None:
    if not c["observer"]["enabled"]:
        return None
    return HumanTorqueObserver(
        _vec(c["observer"]["kf"], master.nv, "observer.kf"),
        _vec(c["observer"]["kl"], master.nv, "observer.kl"),
    )


def _walls(specs: list, k: int) -> CompositeEnvironment | None:
    walls = []
    for n, spec in enumerate(specs):
        faces = [(f["point"], f["normal"]) for f in spec["faces"]]
        wall = Wall(faces, spec["stiffness"], spec.get("damping", 0.0))
        if wall.dim != k:
            raise DimensionError(
                f"walls[{n}] lives in {wall.dim}-D, the task has {k} position coordinates"
            )
        walls.append(wall)
    return CompositeEnvironment(walls) if walls else None


def default_waypoints(duration_s: float, k: int) -> list[list[float]]:
    """A few centimetres around the start: a 3 cm square in the first two axes, 2 cm up."""
    steps = [[0.0] * k, [0.03] + [0.0] * (k - 1)]
    if k >= 2:
        steps += [[0.03, 0.03] + [0.02] * (k - 2), [0.0, 0.03] + [0.0] * (k - 2)]
    steps.append([0.0] * k)
    times = np.linspace(0.1, 0.9, len(steps)) * duration_s
    return [[float(t), *p] for t, p in zip(times, steps, strict=True)]


def _operator(section: dict, s1, d0, duration_s: float, pose: bool) -> ImpedanceOperator:
    k = len(s1.x)
    x1_0 = s1.x
    if section["waypoints"] is None and section["csv"] is None:
        section["waypoints"] = default_waypoints(duration_s, k)
        section["origin"] = "start"
    if section["csv"] is not None:
        path = ReferencePath.from_csv(section["csv"])
        if section["origin"] == "start":
            path = path.shifted(x1_0)
    else:
        times, points = [], []
        for row in section["waypoints"]:
            times.append(float(row[0]))
            points.append(_waypoint(row[1:], x1_0, section["origin"]))
        path = ReferencePath(times, points, section["interpolation"])
    if path.dim != k:
        raise DimensionError(f"operator path points are {path.dim}-D, the task has {k} positions")
    diag = np.diag(d0.M_L)
    if section["stiffness"] is None or section["damping"] is None:
        kh, dh = _frequency_gains(section, diag[:k].copy())
        section["stiffness"] = kh.tolist() if section["stiffness"] is None else section["stiffness"]
        section["damping"] = dh.tolist() if section["damping"] is None else section["damping"]
    if pose and section["rotational_stiffness"] is None:
        kr, dr = _frequency_gains(section, np.array([diag[3:].mean()]))
        section["rotational_stiffness"], section["rotational_damping"] = float(kr[0]), float(dr[0])
    return ImpedanceOperator(
        path,
        _vec(section["stiffness"], k, "operator.stiffness"),
        _vec(section["damping"], k, "operator.damping"),
        rotational_stiffness=section["rotational_stiffness"] or 0.0,
        rotational_damping=section["rotational_damping"] or 0.0,
        clutch=section["clutch"],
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
