"""`Robot`: one arm, owning its Pinocchio model and data."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from teleop.errors import DimensionError, FrameNotFoundError, RobotModelError, listing
from teleop.jit.dynamics_kernel import inertia_solve
from teleop.robot.joint_limits import JointLimits
from teleop.robot.mimic_expansion import MimicExpansion
from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import TaskSpace
from teleop.robot.urdf_loading import (
    UrdfSource,
    build_model,
    check_urdf,
    default_frame,
    example_robot_data_source,
    resolve_urdf_path,
)

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class TaskKinematics(NamedTuple):
    """End-effector task position x [m], velocity xdot, Jacobian J, orientation R (pose)."""

    x: np.ndarray
    xdot: np.ndarray
    J: np.ndarray
    R: np.ndarray | None = None


class Robot:
    """One arm: a Pinocchio model, its data, an end-effector frame and a task space.

    All the dynamics come from Pinocchio. :meth:`update` computes, for one state and in
    one kinematics pass, everything a control step needs (M, C, g, x, J, Jdot); the
    single getters (:meth:`mass_matrix`, ...) are conveniences built on it.

    Attributes:
        model: The Pinocchio model (mimic joints coupled, nq/nv are the robot's dofs).
        name: A short name for messages and logs.
        frame: The end-effector frame name.
        task: The task space.
        limits: Joint limits from the URDF.
        source: The URDF this robot came from.
    """

    def __init__(
        self,
        model: pin.Model,
        frame: str,
        task: str | TaskSpace,
        *,
        source: UrdfSource | None = None,
        twin: MimicExpansion | None = None,
        name: str | None = None,
        gravity: bool = True,
    ):
        self.model = model
        self.data = model.createData()
        self.name = name or model.name
        self.source = source
        self.task = TaskSpace.parse(task)
        self._twin = twin
        if not gravity:
            model.gravity.linear[:] = 0.0
            if twin is not None:
                twin.model.gravity.linear[:] = 0.0
        self._gravity_on = bool(np.any(model.gravity.linear != 0.0))
        self.frame = frame
        self.frame_id = self._frame_id(model, frame)
        self._dyn_model = twin.model if twin is not None else model
        self._dyn_data = twin.data if twin is not None else self.data
        self._dyn_frame_id = self._frame_id(self._dyn_model, frame)
        self.limits = JointLimits.from_model(model)
        self._rows = _index(self.task.rows)
        self._xrows = _index(self.task.position_rows)
        self._nq, self._nv = model.nq, model.nv
        self._pose = self.task.is_pose
        self._plain_q = model.nq == model.nv
        self.reference_q = pin.neutral(model)

    # ------------------------------------------------------------------ building
    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        frame: str = "ee",
        task: str | TaskSpace = "xy",
        *,
        locked_joints: Sequence[str] | None = None,
        gravity: bool = True,
        name: str | None = None,
    ) -> Robot:
        """Load a robot from a URDF file, or from the name of a URDF teleop ships.

        Args:
            path: A ``.urdf`` path, or a shipped name such as ``"planar_3r"``.
            frame: End-effector frame name.
            task: Task-space axes, e.g. ``"xy"`` or ``"xyz"``.
            locked_joints: Joints to lock at zero. ``None`` locks the joints that do not
                move ``frame`` (grippers, other branches); ``[]`` locks none.
            gravity: ``False`` zeroes the model's gravity.
            name: Short name (default: the URDF's robot name).

        Raises:
            RobotModelError: missing, malformed or unloadable URDF.
            FrameNotFoundError: ``frame`` is not in the model (the message lists frames).
            TaskSpaceError: ``task`` is not a valid axis set.
        """
        source = check_urdf(resolve_urdf_path(path))
        return cls._from_source(source, frame, task, locked_joints, gravity, name)

    @classmethod
    def from_example_robot_data(
        cls,
        name: str,
        frame: str | None = None,
        task: str | TaskSpace = "xyz",
        *,
        locked_joints: Sequence[str] | None = None,
        gravity: bool = True,
    ) -> Robot:
        """Load a robot shipped by ``example-robot-data`` (``"panda"``, ``"ur5"``, ...).

        Args:
            name: The robot's name in example-robot-data.
            frame: End-effector frame (default: one named like a TCP or tool, else the last).
            task: Task-space axes.
            locked_joints: As in :meth:`from_urdf`; by default a Panda's fingers are locked.
            gravity: ``False`` zeroes the model's gravity.
        """
        source = example_robot_data_source(name)
        if frame is None:
            frame = default_frame(build_model(source, mimic=False))
        return cls._from_source(source, frame, task, locked_joints, gravity, name)

    @classmethod
    def _from_source(cls, source, frame, task, locked_joints, gravity, name) -> Robot:
        twin = build_model(source, mimic=False)
        cls._frame_id(twin, frame)
        task = TaskSpace.parse(task)
        lock = _joints_off_path(twin, frame) if locked_joints is None else list(locked_joints)
        if lock:
            twin = _lock_joints(twin, lock)
        mimics = tuple(
            m
            for m in source.mimics
            if twin.existJointName(m.joint) and twin.existJointName(m.mimicked)
        )
        if not mimics:
            robot = cls(twin, frame, task, source=source, name=name, gravity=gravity)
        else:
            model = build_model(source, mimic=True)
            lock = [n for n in lock if model.existJointName(n)]
            model = _lock_joints(model, lock) if lock else model
            expansion = MimicExpansion(model, twin, mimics)
            robot = cls(
                model, frame, task, source=source, twin=expansion, name=name, gravity=gravity
            )
        robot.reference_q = _reference_configuration(robot.model, source.reference_q)
        return robot

    @staticmethod
    def _frame_id(model: pin.Model, frame: str) -> int:
        if not model.existFrame(frame):
            names = [f.name for f in model.frames if f.name != "universe"]
            raise FrameNotFoundError(
                f"frame {frame!r} not found in robot {model.name!r}; frames: {listing(names)}"
            )
        return model.getFrameId(frame)

    # ---------------------------------------------------------------- properties
    @property
    def nq(self) -> int:
        """Configuration size."""
        return self.model.nq

    @property
    def nv(self) -> int:
        """Number of degrees of freedom (velocity size)."""
        return self.model.nv

    @property
    def task_dim(self) -> int:
        """Task-space dimension m."""
        return self.task.dim

    @property
    def joint_names(self) -> list[str]:
        """Names of the actuated joints, one per degree of freedom group, in v order."""
        return [
            self.model.names[j]
            for j in range(1, self.model.njoints)
            if self.model.joints[j].nv > 0 and self.model.joints[j].idx_v >= 0
        ]

    @property
    def frame_names(self) -> list[str]:
        """Names of all frames of the model."""
        return [f.name for f in self.model.frames]

    @property
    def has_gravity(self) -> bool:
        """Whether the model's gravity is non-zero."""
        return self._gravity_on

    def neutral(self) -> np.ndarray:
        """The model's neutral configuration (nq,)."""
        return pin.neutral(self.model)

    # ------------------------------------------------------------------- update
    def update(self, q: np.ndarray, v: np.ndarray | None = None) -> RobotState:
        """Dynamics and task kinematics at (q, v), from one kinematics update.

        One ``crba`` (M) and one ``computeCoriolisMatrix`` pass, which also leaves the
        joint Jacobians and their time variation in ``data``; the frame placement,
        J and Jdot are read from there. g needs a pass only when gravity is on; the potential
        energy then comes from the joint placements already there.

        Args:
            q: Joint configuration (nq,).
            v: Joint velocity (nv,) [rad/s]; zero when omitted.
        """
        q = self.check_q(q)
        v = np.zeros(self._nv) if v is None else self.check_v(v)
        tw = self._twin
        qd, vd = (q, v) if tw is None else tw.expand(q, v)
        model, data, fid = self._dyn_model, self._dyn_data, self._dyn_frame_id
        M = pin.crba(model, data, qd)
        C = pin.computeCoriolisMatrix(model, data, qd, vd)
        placement = pin.updateFramePlacement(model, data, fid)
        J = pin.getFrameJacobian(model, data, fid, _LWA)[self._rows]
        Jdot = pin.getFrameJacobianTimeVariation(model, data, fid, _LWA)[self._rows]
        x = placement.translation[self._xrows]  # the binding returns copies
        R = placement.rotation if self._pose else None
        g = U = None
        if self._gravity_on:
            g = pin.computeGeneralizedGravity(model, data, qd)
            U = pin.computePotentialEnergy(model, data)  # from the placements of this pass
        if tw is None:
            xdot = J @ v
        else:
            M, C, J, Jdot, xdot = tw.reduce(M, C, J, Jdot, vd)
            g = None if g is None else tw.G.T @ g
        g = np.zeros(self._nv) if g is None else g
        return RobotState(q, v, M, C, g, x, xdot, J, Jdot, R, 0.0 if U is None else U)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Joint-space inertia M(q) [kg m^2], full symmetric (CRBA)."""
        return self.update(q).M

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Coriolis matrix C(q, v) [kg m^2/s], Pinocchio's, so that Mdot = C + C^T."""
        return self.update(q, v).C

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """Generalized gravity g(q) [N m]."""
        return self.update(q).g

    def task_position(self, q: np.ndarray) -> np.ndarray:
        """Task position x(q) (task_dim,) [m], eq. (5)."""
        return self.update(q).x

    def task_jacobian(self, q: np.ndarray) -> np.ndarray:
        """Task Jacobian J(q) (task_dim, nv) [m/rad], eq. (6)."""
        return self.update(q).J

    def task_jacobian_dot(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Time derivative Jdot(q, v) (task_dim, nv) of the task Jacobian along v."""
        return self.update(q, v).Jdot

    def task_kinematics(self, q: np.ndarray, v: np.ndarray) -> TaskKinematics:
        """Task position x [m], velocity xdot [m/s] and Jacobian J: what a contact needs.

        One joint-Jacobian pass, cheaper than :meth:`update`; used by the simulator.
        """
        tw = self._twin
        qd, vd = (q, v) if tw is None else tw.expand(q, v)
        model, data, fid = self._dyn_model, self._dyn_data, self._dyn_frame_id
        pin.computeJointJacobians(model, data, qd)
        placement = pin.updateFramePlacement(model, data, fid)
        J = pin.getFrameJacobian(model, data, fid, _LWA)[self._rows]
        if tw is not None:
            J = J @ tw.G
        R = placement.rotation if self._pose else None
        return TaskKinematics(placement.translation[self._xrows], J @ v, J, R)

    def forward_dynamics(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint acceleration qdd [rad/s^2] solving M qdd + C v + g = tau (ABA).

        Models with mimic joints, which ABA rejects, solve with M from CRBA instead.
        """
        if self._twin is None:
            return pin.aba(self.model, self.data, q, v, tau)
        tw = self._twin
        qd, vd = tw.expand(q, v)
        M = tw.congruent(pin.crba(tw.model, tw.data, qd))
        nle = tw.G.T @ pin.nonLinearEffects(tw.model, tw.data, qd, vd)
        return inertia_solve(M, tau - nle)

    def potential_energy(self, q: np.ndarray) -> float:
        """Gravitational potential energy [J], -m g^T c(q); zero without gravity."""
        if not self._gravity_on:
            return 0.0
        model, data = self._dyn_model, self._dyn_data
        qd = q if self._twin is None else self._twin.q(q)
        com = pin.centerOfMass(model, data, qd)
        return -float(data.mass[0] * model.gravity.linear @ com)

    def integrate(self, q: np.ndarray, v: np.ndarray, dt: float) -> np.ndarray:
        """Configuration reached from q along velocity v [rad/s] after dt [s]."""
        if self._plain_q:
            return q + v * dt
        return pin.integrate(self.model, q, v * dt)

    def angles(self, q: np.ndarray) -> np.ndarray:
        """Joint coordinates (nv,) [rad]: q, with continuous joints' (cos, sin) as angles.

        Secondary tasks and the log use these coordinates.
        """
        if self._plain_q:
            return q
        return pin.difference(self.model, pin.neutral(self.model), q)

    def configuration(self, angles: np.ndarray) -> np.ndarray:
        """The configuration q (nq,) with the given joint coordinates (nv,) [rad]."""
        return pin.integrate(self.model, pin.neutral(self.model), np.asarray(angles, float))

    # ------------------------------------------------------------------ display
    def display_models(self) -> tuple[pin.Model, pin.GeometryModel]:
        """The URDF's full model (every joint free) and its visual geometry, for viewers."""
        if getattr(self, "_display", None) is None:
            if self.source is None:
                raise RobotModelError(f"{self.name}: no URDF source to build visuals from")
            full = build_model(self.source, mimic=False)
            try:
                visual = pin.buildGeomFromUrdf(
                    full,
                    str(self.source.path),
                    pin.GeometryType.VISUAL,
                    package_dirs=list(self.source.package_dirs),
                )
            except (RuntimeError, ValueError) as err:
                raise RobotModelError(
                    f"cannot load the visual meshes of {self.name}: {err}"
                ) from None
            self._display = (full, visual)
        return self._display

    def display_q(self, q: np.ndarray) -> np.ndarray:
        """The full model's configuration for q: locked joints at rest, mimics applied."""
        full, _ = self.display_models()
        dyn = self._dyn_model
        qd = q if self._twin is None else self._twin.q(q)
        out = pin.neutral(full)
        for jid in range(1, dyn.njoints):
            src = dyn.joints[jid]
            dst = full.joints[full.getJointId(dyn.names[jid])]
            out[dst.idx_q : dst.idx_q + dst.nq] = qd[src.idx_q : src.idx_q + src.nq]
        return out

    # --------------------------------------------------------------- validation
    def check_q(self, q) -> np.ndarray:
        """Return q as a float array, or raise if it is not of length nq."""
        q = np.asarray(q, dtype=float)
        if q.shape != (self._nq,):
            if q.shape == (self._nv,) and not self._plain_q:
                raise DimensionError(
                    f"{self.name}: q has {q.size} entries, expected nq = {self.nq}; joint angles "
                    f"(nv = {self.nv}) convert with robot.configuration(angles)"
                )
            raise DimensionError(
                f"{self.name}: q has {q.size} entries, expected nq = {self.nq} "
                f"(joints: {listing(self.joint_names)})"
            )
        return q

    def check_v(self, v) -> np.ndarray:
        """Return v as a float array, or raise if it is not of length nv."""
        v = np.asarray(v, dtype=float)
        if v.shape != (self._nv,):
            raise DimensionError(f"{self.name}: v has {v.size} entries, expected nv = {self.nv}")
        return v

    def __repr__(self) -> str:
        return (
            f"Robot({self.name!r}, nq={self.nq}, nv={self.nv}, frame={self.frame!r}, "
            f"task={self.task.spec!r})"
        )


def _index(rows) -> slice | list[int]:
    """Rows as a slice when they are consecutive (a view, no copy), else as a list."""
    rows = list(rows)
    if rows and rows == list(range(rows[0], rows[-1] + 1)):
        return slice(rows[0], rows[-1] + 1)
    return rows


def _joints_off_path(model: pin.Model, frame: str) -> list[str]:
    """Joints that do not move ``frame``: not on its path to the root."""
    joint = model.frames[model.getFrameId(frame)].parentJoint
    on_path = set()
    while joint > 0:
        on_path.add(joint)
        joint = model.parents[joint]
    return [
        model.names[j]
        for j in range(1, model.njoints)
        if j not in on_path and model.joints[j].nv > 0
    ]


def _lock_joints(model: pin.Model, names: Sequence[str]) -> pin.Model:
    """Reduce a model by locking the named joints at their neutral position."""
    missing = [n for n in names if not model.existJointName(n)]
    if missing:
        raise RobotModelError(
            f"cannot lock joints {listing(missing)}: not in the model; "
            f"joints: {listing(model.names[1:])}"
        )
    ids = [model.getJointId(n) for n in names]
    try:
        return pin.buildReducedModel(model, ids, pin.neutral(model))
    except (RuntimeError, ValueError) as err:
        raise RobotModelError(f"cannot lock joints {listing(names)}: {err}") from None


def _reference_configuration(model: pin.Model, by_joint: dict | None) -> np.ndarray:
    """A reference q from per-joint values (an SRDF posture), neutral elsewhere."""
    q = pin.neutral(model)
    for jid in range(1, model.njoints):
        values = (by_joint or {}).get(model.names[jid])
        joint = model.joints[jid]
        if values is not None and len(values) == joint.nq and joint.idx_q >= 0:
            q[joint.idx_q : joint.idx_q + joint.nq] = values
    return q
