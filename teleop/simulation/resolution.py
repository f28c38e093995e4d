"""Robot-dependent checks and defaults of a config: a pure map (config, robots) -> config.

What the config model cannot check alone is checked here, once the robots are loaded:
vector lengths (gains, ``q0``, waypoints, walls), joint indices, the operator CSV. Gains
left out are computed at the initial state (docs/sampling.md for the choice of rates):

* shape: Kp = w^2 diag(M_E), Kv = 2 zeta w diag(M_E) (``shape.natural_frequency_hz``,
  ``shape.damping_ratio``), isotropic over the rotation axes of a pose;
* null space: K = w^2 diag(M2), D = 2 zeta w diag(M2) on the joints;
* operator: K_h = w^2 diag(M_L), D_h = 2 zeta w diag(M_L), the hand's own impedance against
  the locked inertia it moves.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from teleop.configs.config_errors import bad_value, where_note
from teleop.configs.config_model import PairConfigModel
from teleop.configs.pair_config import PairConfig
from teleop.decomposition import PassiveDecomposition
from teleop.errors import ConfigError, DimensionError
from teleop.mapping import WorkspaceMapping
from teleop.robot.initial_configuration import initial_configuration
from teleop.robot.robot import Robot
from teleop.robot.task_rank import check_task_rank
from teleop.robot.task_space import TASK_SPECS, TaskSpace
from teleop.simulation.operator_csv import check_operator_csv

#: The keys that make a pair: a refused pair is blamed on them.
PAIR_KEYS = ("task.axes", "master.urdf", "master.frame", "master.locked_joints", "slave.urdf")
PAIR_KEYS += ("slave.frame", "slave.locked_joints")
#: Where the value of a key came from (:meth:`PairConfig.origin`).
Origin = Callable[[str], str]


class StartState(NamedTuple):
    """The pair at its initial configuration: mapping, decomposition and states."""

    mapping: WorkspaceMapping
    decomposition: PassiveDecomposition
    s1: Any
    s2: Any
    d0: Any


def resolve(config: PairConfig, master: Robot, slave: Robot) -> PairConfig:
    """A new config with every robot-dependent default filled in; ``config`` is not changed.

    Raises:
        ConfigError, DimensionError: one line naming the key, its value and what fits.
    """
    c = config.model
    check_pair(master, slave, config.origin(*PAIR_KEYS))
    check_lengths(c, master, slave, config.origin)
    q1 = initial_q(master, c.master.q0, "master", config.origin("master.q0"))
    q2 = initial_q(slave, c.slave.q0, "slave", config.origin("slave.q0"))
    start = start_state(c, master, slave, q1, q2)
    changes: dict[str, Any] = {"master.q0": q1.tolist(), "slave.q0": q2.tolist()}
    if c.settling_time_s is None:
        changes["settling_time_s"] = 0.25 * c.duration_s
    pose = master.task.is_pose
    changes |= _shape_gains(c, start.d0, pose)
    if c.null_space.tasks:
        changes |= _gains(c.null_space, "null_space", "gain", "damping", np.diag(start.s2.M))
    changes |= _operator_defaults(c, start, pose)
    return config.with_overrides(changes).with_origin(config)


def start_state(c: PairConfigModel, master: Robot, slave: Robot, q1, q2) -> StartState:
    """Mapping and decomposition of the config, started at (q1, q2), and d0 there."""
    mp = c.mapping
    mapping = WorkspaceMapping(master.task, mp.scale, mp.rotation_rpy, mp.offset, mp.anchoring)
    decomposition = PassiveDecomposition(c.mode, float(c.singular_threshold))
    s1, s2 = master.update(q1), slave.update(q2)
    mapping.start(s1, s2)
    d0 = decomposition.decompose(mapping.apply(s1), s2)
    return StartState(mapping, decomposition, s1, s2, d0)


def check_pair(master: Robot, slave: Robot, source: str = "<dict>") -> None:
    """The master square in the task space, the slave at least as wide, both able to move it.

    Args:
        master: The master arm.
        slave: The slave arm.
        source: Where the pair was given (the config file, or the changes to it).

    Raises:
        DimensionError: the master is not square (n1 != m), the slave is narrower than the
            task (n2 < m), or an arm's task Jacobian is rank-deficient everywhere
            (:func:`teleop.robot.task_rank.check_task_rank`).
    """
    m = master.task_dim
    if master.nv != m:
        raise DimensionError(
            f"master {master.name!r} has n1 = {master.nv} joints but the task "
            f"{master.task.spec!r} has dimension {m}: the master must be square in the task "
            f"space (n1 = task dimension); {_master_way_out(master.nv)}{where_note(source)}"
        )
    if slave.nv < m:
        raise DimensionError(
            f"slave {slave.name!r} has n2 = {slave.nv} joints, fewer than the task "
            f"{slave.task.spec!r} needs ({m}); choose a smaller task or another arm"
            f"{where_note(source)}"
        )
    for which, robot in (("master", master), ("slave", slave)):
        check_task_rank(robot, which, source)


def _master_way_out(n1: int) -> str:
    """The tasks a master of n1 joints fits, or the dimensions the tasks have."""
    fits = [spec for spec in TASK_SPECS if TaskSpace.parse(spec).dim == n1]
    if fits:
        return (
            f"choose --task {' or '.join(fits)} (task.axes in a config; dimension {n1}) "
            "or another master"
        )
    dims = ", ".join(f"{spec} {TaskSpace.parse(spec).dim}" for spec in TASK_SPECS)
    return (
        f"no task has dimension {n1} (tasks and dimensions: {dims}): choose a non-redundant "
        "master with as many joints as the task's dimension (the redundant arm is the slave)"
    )


def check_lengths(c: PairConfigModel, master: Robot, slave: Robot, origin: Origin) -> None:
    """Every vector as long as the robots need, every joint index inside the slave.

    Args:
        c: The config's model.
        master: The master arm.
        slave: The slave arm.
        origin: Where the value of a key came from (:meth:`PairConfig.origin`), for messages.
    """
    k = len(master.task.position_rows)
    sizes = {
        "m": (master.task_dim, "task coordinate"),
        "n1": (master.nv, "master joint"),
        "n2": (slave.nv, "slave joint"),
        "k": (k, "position coordinate"),
    }
    for path, value, size in _sized(c):
        if isinstance(value, list):
            scalar_ok = not path.endswith(("q_ref", "offset", "point"))
            _exact(path, value, *sizes[size], origin(path), scalar_ok=scalar_ok)
    for j, task in enumerate(c.null_space.tasks):
        if any(i >= slave.nv for i in getattr(task, "joints", [])):
            need = f"must be slave joint indices 0 .. {slave.nv - 1} ({slave.name!r})"
            key = f"null_space.tasks[{j}].joints"
            raise bad_value(key, need, task.joints, origin(key))
    _check_path(c, k, origin)


def _sized(c: PairConfigModel) -> list[tuple[str, object, str]]:
    """(key path, value, size name) of every vector whose length the robots fix."""
    sized = [("shape.kp", c.shape.kp, "m"), ("shape.kv", c.shape.kv, "m")]
    sized += [("null_space.gain", c.null_space.gain, "n2")]
    sized += [("null_space.damping", c.null_space.damping, "n2")]
    sized += [("observer.kf", c.observer.kf, "n1"), ("observer.kl", c.observer.kl, "n1")]
    sized += [("mapping.offset", c.mapping.offset, "k")]
    sized += [("operator.stiffness", c.operator.stiffness, "k")]
    sized += [("operator.damping", c.operator.damping, "k")]
    for n, wall in enumerate(c.walls):
        sized += [(f"walls[{n}].stiffness", wall.stiffness, "k")]
        sized += [(f"walls[{n}].damping", wall.damping, "k")]
        sized += [
            (f"walls[{n}].faces[{f}].point", face.point, "k") for f, face in enumerate(wall.faces)
        ]
    for j, task in enumerate(c.null_space.tasks):
        for name in ("q_ref", "weights"):
            sized += [(f"null_space.tasks[{j}].{name}", getattr(task, name, None), "n2")]
    return sized


def _exact(path, value, n, what, source, scalar_ok=False) -> None:
    if len(value) != n:
        need = f"must have {n} entries (one per {what})" + (" or be one number" * scalar_ok)
        raise bad_value(path, need, value, source)


def _check_path(c: PairConfigModel, k: int, origin: Origin) -> None:
    op = c.operator
    if op.csv is not None:
        check_operator_csv(op.csv, k, origin("operator.csv"))
        return
    if op.circle is not None and max(op.circle.axes) >= k:
        need = f"must be two indices below the task's {k} position coordinates"
        key = "operator.circle.axes"
        raise bad_value(key, need, op.circle.axes, origin(key))
    for j, row in enumerate(op.waypoints or []):
        if row[1:] != ["start"] and len(row) != k + 1:
            need = f"must be [t_s, 'start'] or [t_s, x_0 .. x_{k - 1}] ({k} positions [m])"
            key = f"operator.waypoints[{j}]"
            raise bad_value(key, need, row, origin(key))
    times = [row[0] for row in op.waypoints or []]
    if any(b <= a for a, b in zip(times, times[1:], strict=False)):
        key = "operator.waypoints"
        raise bad_value(key, "must have increasing times", times, origin(key))


def initial_q(
    robot: Robot, q0: list[float] | None, which: str, source: str = "<dict>"
) -> np.ndarray:
    """The configured q0 (joint angles or a configuration), or one away from singularities.

    Args:
        robot: The arm.
        q0: The configured ``q0`` (None: chosen).
        which: ``"master"`` or ``"slave"``, for messages.
        source: Where ``q0`` came from, for messages.
    """
    if q0 is None:
        q = initial_configuration(robot)
    else:
        q = np.asarray(q0, dtype=float)
        if q.shape == (robot.nv,) and robot.nq != robot.nv:
            q = robot.configuration(q)  # joint angles of an arm with continuous joints
        if q.shape != (robot.nq,):
            raise DimensionError(
                f"{which}.q0 has {q.size} entries, expected nq = {robot.nq} for {robot.name!r}"
                f"{where_note(source)}"
            )
    outside = robot.limits.violation(q)
    if np.any(outside):
        k = int(np.argmax(outside))
        raise ConfigError(
            f"{which}.q0[{k}] = {q[k]:.4g} is outside the joint limits "
            f"[{robot.limits.lower[k]:.4g}, {robot.limits.upper[k]:.4g}]{where_note(source)}"
        )
    return q


def frequency_gains(section, inertia_diag: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """w^2 I and 2 zeta w I for the section's natural frequency [Hz] and damping ratio."""
    w = 2 * np.pi * float(section.natural_frequency_hz)
    return w**2 * inertia_diag, 2 * float(section.damping_ratio) * w * inertia_diag


def _gains(section, where: str, k_name: str, d_name: str, diag: np.ndarray) -> dict:
    """The computed gains of a section for the keys left out (None)."""
    if getattr(section, k_name) is not None and getattr(section, d_name) is not None:
        return {}
    k, d = frequency_gains(section, diag.copy())
    out = {}
    if getattr(section, k_name) is None:
        out[f"{where}.{k_name}"] = k.tolist()
    if getattr(section, d_name) is None:
        out[f"{where}.{d_name}"] = d.tolist()
    return out


def _shape_gains(c: PairConfigModel, d0, pose: bool) -> dict:
    diag = np.diag(d0.M_E).copy()
    if pose:  # an isotropic rotational spring keeps the log-map potential exact
        diag[3:] = diag[3:].mean()
    return _gains(c.shape, "shape", "kp", "kv", diag)


def _operator_defaults(c: PairConfigModel, start: StartState, pose: bool) -> dict:
    op, k = c.operator, len(start.s1.x)
    out: dict[str, Any] = {}
    if op.waypoints is None and op.csv is None and op.circle is None:
        out["operator.waypoints"] = default_waypoints(c.duration_s, k)
        out["operator.origin"] = "start"
    diag = np.diag(start.d0.M_L)
    out |= _gains(op, "operator", "stiffness", "damping", diag[:k])
    if pose and op.rotational_stiffness is None:
        kr, dr = frequency_gains(op, np.array([diag[3:].mean()]))
        out["operator.rotational_stiffness"] = float(kr[0])
        out["operator.rotational_damping"] = float(dr[0])
    return out


def default_waypoints(duration_s: float, k: int) -> list[list[float]]:
    """A few centimetres around the start: a 3 cm square in the first two axes, 2 cm up."""
    steps = [[0.0] * k, [0.03] + [0.0] * (k - 1)]
    if k >= 2:
        steps += [[0.03, 0.03] + [0.02] * (k - 2), [0.0, 0.03] + [0.0] * (k - 2)]
    steps.append([0.0] * k)
    times = np.linspace(0.1, 0.9, len(steps)) * duration_s
    return [[float(t), *p] for t, p in zip(times, steps, strict=True)]
