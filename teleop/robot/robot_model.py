"""`RobotModel`: what one arm is, before any state: model, frame, task, sizes, coordinates.

:class:`~teleop.robot.robot.Robot` adds what is computed at a state (its ``update``).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from teleop.errors import FrameNotFoundError, listing
from teleop.jit.checks_kernel import all_finite
from teleop.robot.joint_limits import JointLimits
from teleop.robot.mimic_expansion import MimicExpansion
from teleop.robot.state_checks import state_error
from teleop.robot.task_space import TaskSpace
from teleop.robot.urdf_loading import UrdfSource

_EMPTY = np.zeros(0)


class RobotModel:
    """One arm's Pinocchio model, its data, an end-effector frame and a task space.

    A model with URDF mimic joints runs its dynamics on an independent-joint twin
    (:attr:`twin`, see :class:`MimicExpansion` and ``docs/paper_models.md``), whose
    results are reduced to the robot's own coordinates.

    Attributes:
        model: The Pinocchio model (mimic joints coupled, nq/nv are the robot's dofs).
        data: Its data (this object's: pass your own to Pinocchio elsewhere).
        name: A short name for messages and logs.
        frame: The end-effector frame name.
        task: The task space.
        limits: Joint limits from the URDF.
        source: The URDF this robot came from.
        reference_q: A reference configuration (nq,): an SRDF posture, else neutral.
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
        reference_q: np.ndarray | None = None,
    ):
        self.model = model
        self.data = model.createData()
        self.name = name or model.name
        self.source = source
        self.task = TaskSpace.parse(task)
        self.frame = frame
        frame_index(model, frame)
        self.limits = JointLimits.from_model(model)
        self.reference_q = pin.neutral(model) if reference_q is None else reference_q
        self._twin = twin
        self._gravity_on = bool(np.any(model.gravity.linear != 0.0))
        self._dyn_model = twin.model if twin is not None else model
        self._dyn_data = twin.data if twin is not None else self.data
        self._fid = frame_index(self._dyn_model, frame)
        self._rows = _index(self.task.rows)
        self._xrows = _index(self.task.position_rows)
        self._nq, self._nv = model.nq, model.nv
        self._pose = self.task.is_pose
        self._plain_q = model.nq == model.nv

    # ---------------------------------------------------------------- properties
    @property
    def nq(self) -> int:
        """Configuration size."""
        return self._nq

    @property
    def nv(self) -> int:
        """Number of degrees of freedom (velocity size)."""
        return self._nv

    @property
    def task_dim(self) -> int:
        """Task-space dimension m."""
        return self.task.dim

    @property
    def joint_names(self) -> list[str]:
        """Names of the actuated joints, one per degree of freedom group, in v order."""
        m = self.model
        return [
            m.names[j] for j in range(1, m.njoints) if m.joints[j].nv > 0 and m.joints[j].idx_v >= 0
        ]

    @property
    def frame_names(self) -> list[str]:
        """Names of all frames of the model."""
        return [f.name for f in self.model.frames]

    @property
    def has_gravity(self) -> bool:
        """Whether the model's gravity is non-zero."""
        return self._gravity_on

    @property
    def twin(self) -> MimicExpansion | None:
        """The independent-joint twin the dynamics run on, for a model with mimic joints."""
        return self._twin

    @property
    def dynamics_model(self) -> pin.Model:
        """The model the dynamics run on: the twin's, else :attr:`model` (read it, do not edit).

        Its configuration is ``twin.q(q)`` (q itself without a twin); the end-effector frame
        is ``dynamics_model.getFrameId(frame)``.
        """
        return self._dyn_model

    def neutral(self) -> np.ndarray:
        """The model's neutral configuration (nq,)."""
        return pin.neutral(self.model)

    # --------------------------------------------------------- joint coordinates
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

    # --------------------------------------------------------------- validation
    def check_q(self, q) -> np.ndarray:
        """Return q as a float array, or raise if it is not of length nq or not finite."""
        q = np.asarray(q, dtype=float)
        if q.shape != (self._nq,) or not all_finite(q, _EMPTY):
            raise state_error(self, q, None)
        return q

    def check_v(self, v) -> np.ndarray:
        """Return v as a float array, or raise if it is not of length nv or not finite."""
        v = np.asarray(v, dtype=float)
        if v.shape != (self._nv,) or not all_finite(v, _EMPTY):
            raise state_error(self, None, v)
        return v

    def _checked(self, q, v=None) -> tuple[np.ndarray, np.ndarray]:
        """Checked (q, v) in the dynamics model's coordinates (a twin's buffers: use at once)."""
        q = self.check_q(q)
        return self._expand(q, np.zeros(self._nv) if v is None else self.check_v(v))

    def _expand(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q, v) in the dynamics model's coordinates, unchecked (a twin's buffers)."""
        return (q, v) if self._twin is None else self._twin.expand(q, v)

    def __repr__(self) -> str:
        return (
            f"Robot({self.name!r}, nq={self.nq}, nv={self.nv}, frame={self.frame!r}, "
            f"task={self.task.spec!r})"
        )


def frame_index(model: pin.Model, frame: str) -> int:
    """The id of ``frame`` in ``model``.

    Raises:
        FrameNotFoundError: the model has no such frame (the message lists its frames).
    """
    if not model.existFrame(frame):
        names = [f.name for f in model.frames if f.name != "universe"]
        raise FrameNotFoundError(
            f"frame {frame!r} not found in robot {model.name!r}; frames: {listing(names)}"
        )
    return model.getFrameId(frame)


def _index(rows) -> slice | list[int]:
    """Rows as a slice when they are consecutive (a view, no copy), else as a list."""
    rows = list(rows)
    if rows and rows == list(range(rows[0], rows[-1] + 1)):
        return slice(rows[0], rows[-1] + 1)
    return rows
