"""Mapping the master's task space onto the slave's: scaling, rotation, offset, anchoring.

The master's task coordinates are mapped before the decomposition sees them:

    p1~ = o + s R_m p1,     R1~ = R_o R_m R1,     J1~ = diag(s R_m, R_o R_m) J1

(for a position task R_m acts on the kept axes only and must map them onto themselves). The
decomposition then coordinates p1~ with p2. This is a change of coordinates on the master's
side only, so power is preserved: f~^T p1~dot = (s R_m^T f~)^T p1dot. What changes is what each
side feels: the master's task inertia in mapped coordinates is M1b / s^2, so with s > 1 (the
slave moves more than the master) the master weighs less in the locked system
M_L = M1b / s^2 + M2b, and a slave-side force f reaches the operator's hand as s R_m^T f: forces
are scaled by the same s as motions, as in power-scaled tele-operation (Lee & Li, 2005).

Anchoring: ``absolute`` keeps the configured offset (the paper: x2 goes to x1); ``relative``
latches o (and R_o for a pose) at start so that the coordination error starts at zero, and a
clutch release latches them again.
"""

from __future__ import annotations

import numpy as np

from teleop.errors import ConfigError, listing
from teleop.jit.mapping_kernel import map_task_state
from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import TaskSpace

ANCHORINGS = ("absolute", "relative")


def rotation_from_rpy(rpy) -> np.ndarray:
    """Rotation matrix from roll, pitch, yaw [rad] (URDF convention, Rz Ry Rx)."""
    import pinocchio as pin

    return pin.rpy.rpyToMatrix(*np.asarray(rpy, dtype=float))


class WorkspaceMapping:
    """Maps master task states into the slave's task coordinates.

    Args:
        task: The task space both arms share.
        scale: Motion scale s (slave motion / master motion) [-].
        rotation: R_m (3, 3), or roll-pitch-yaw [rad] (3,).
        offset: o [m], the slave position for a master at the origin (absolute anchoring).
        anchoring: ``"absolute"`` or ``"relative"``.
    """

    def __init__(
        self,
        task: TaskSpace,
        scale: float = 1.0,
        rotation=None,
        offset=None,
        anchoring: str = "absolute",
    ):
        if anchoring not in ANCHORINGS:
            raise ConfigError(f"anchoring {anchoring!r} is not known; use {listing(ANCHORINGS)}")
        if scale <= 0:
            raise ConfigError(f"mapping scale must be positive, got {scale}")
        self.task = task
        self.scale = float(scale)
        R = np.eye(3) if rotation is None else np.asarray(rotation, dtype=float)
        R = rotation_from_rpy(R) if R.shape == (3,) else R
        rows = task.position_rows
        self._Rp = R[np.ix_(rows, rows)]  # acts on the kept position axes
        if not np.allclose(self._Rp @ self._Rp.T, np.eye(len(rows)), atol=1e-9):
            raise ConfigError(
                f"mapping rotation must map the task axes {task.spec!r} onto themselves"
            )
        self._Rm = R
        self.offset = np.zeros(len(rows)) if offset is None else np.array(offset, float)
        if self.offset.shape != (len(rows),):
            raise ConfigError(f"mapping offset needs {len(rows)} entries for task {task.spec!r}")
        self._Ro = np.eye(3)
        self.anchoring = anchoring
        self._identity = self.scale == 1.0 and np.allclose(R, np.eye(3)) and not np.any(self.offset)
        self._left = self._jacobian_map()

    def _jacobian_map(self) -> np.ndarray:
        m = self.task.dim
        L = np.zeros((m, m))
        k = len(self.task.position_rows)
        L[:k, :k] = self.scale * self._Rp
        if self.task.is_pose:
            L[3:, 3:] = self._Ro @ self._Rm
        return L

    def latch(self, master: RobotState, slave: RobotState) -> None:
        """Make the mapped master coincide with the slave now (relative anchoring, clutch)."""
        self.offset = slave.x - self.scale * self._Rp @ master.x
        if self.task.is_pose:
            self._Ro = slave.R @ (self._Rm @ master.R).T
        self._identity = False
        self._left = self._jacobian_map()

    def start(self, master: RobotState, slave: RobotState) -> None:
        """Latch at the start of a run when the anchoring is relative."""
        if self.anchoring == "relative":
            self.latch(master, slave)

    def apply(self, s: RobotState) -> RobotState:
        """The master state in the slave's task coordinates (x, R, J, Jdot, xdot)."""
        if self._identity:
            return s
        x, xdot = np.empty(len(s.x)), np.empty(len(s.xdot))
        J, Jdot = np.empty(s.J.shape), np.empty(s.Jdot.shape)
        L, Rp = self._left, self._Rp
        map_task_state(L, Rp, self.scale, self.offset, s.x, s.xdot, s.J, s.Jdot, x, xdot, J, Jdot)
        R = None if s.R is None else self._Ro @ self._Rm @ s.R
        return RobotState(s.q, s.v, s.M, s.C, s.g, x, xdot, J, Jdot, R, s.potential_energy)
