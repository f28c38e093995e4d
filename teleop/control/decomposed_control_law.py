"""`DecomposedControlLaw`: decomposition and the three controllers as one compiled call.

What :meth:`PassiveDecomposition.decompose` followed by :class:`ShapeController` (32),
:class:`LockedController` (35) and :class:`NullSpaceController` (37) compute, fused into one
numba kernel (:mod:`teleop.jit.decomposed_control_kernel`) that forms only what the torques
need. ``tests/test_decomposed_control_law.py`` checks it against that reference path.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.control.null_space_controller import NullSpaceController
from teleop.control.shape_controller import ShapeController
from teleop.decomposition.passive_decomposition import PassiveDecomposition
from teleop.jit.decomposed_control_kernel import decomposed_control
from teleop.jit.task_inverse import CONSISTENT, PAPER
from teleop.robot.robot_state import RobotState


class LawTorques(NamedTuple):
    """Torques of one tick before gravity compensation and saturation.

    Attributes:
        tau1: Master joint torque S^T [tau_L; tau_E], master rows (n1,) [N m].
        tau2: Slave joint torque, slave rows (n2,) [N m] (without the null-space term).
        tau_L: Locked force (m,) [N], eq. (35).
        tau_E: Shape force (m,) [N], eq. (32).
        tau_null: Projected null-space torque (n2,) [N m], eq. (37).
        damped: Some task inverse was damped near a singularity.
    """

    tau1: np.ndarray
    tau2: np.ndarray
    tau_L: np.ndarray
    tau_E: np.ndarray
    tau_null: np.ndarray
    damped: bool


class DecomposedControlLaw:
    """The decomposed bilateral control law of one tick, compiled.

    Args:
        decomposition: Gives the mode (inverses) and the singular-value threshold.
        shape: Shape gains Kp, Kv (read at every call: changing them takes effect).
        null_space: Null-space controller (its task gradient is evaluated in Python), or None.
        n1: Master's number of joints (velocity dimension).
        n2: Slave's number of joints.
    """

    def __init__(
        self,
        decomposition: PassiveDecomposition,
        shape: ShapeController,
        null_space: NullSpaceController | None,
        n1: int,
        n2: int,
    ):
        self.decomposition = decomposition
        self._mode = CONSISTENT if decomposition.mode == "consistent" else PAPER
        self._threshold = float(decomposition.singular_threshold)
        self.shape = shape
        self.null_space = null_space
        self._zeros = np.zeros(n2)
        self._damping_source = self._null_damping = None
        m = len(shape.kp)
        self._splits = (n1, n1 + n2, n1 + n2 + m, n1 + n2 + 2 * m)
        self._out_size = n1 + 2 * n2 + 2 * m

    def _damping(self) -> np.ndarray:
        """D_null as a vector (n2,) [N m s/rad], rebuilt when the controller's changes."""
        source = 0.0 if self.null_space is None else self.null_space.damping
        if source is not self._damping_source:
            self._damping_source = source
            self._null_damping = np.broadcast_to(np.asarray(source, float), self._zeros.shape)
            self._null_damping = np.ascontiguousarray(self._null_damping)
        return self._null_damping

    def torques(
        self,
        master: RobotState,
        slave: RobotState,
        xE: np.ndarray,
        tau_h: np.ndarray,
        tau_e: np.ndarray,
    ) -> LawTorques:
        """Torques for the master (in mapped coordinates) and the slave states.

        Args:
            master: Master state, mapped into the slave's task coordinates.
            slave: Slave state.
            xE: Coordination error (m,) [m] (and [rad] for a pose).
            tau_h: Human joint torque the controller uses (n1,) [N m].
            tau_e: Environment joint torque on the slave (n2,) [N m].
        """
        null = self.null_space
        tau_n = self._zeros if null is None else null.gradient_torque(slave)
        out = np.empty(self._out_size)
        args = (
            master.J, master.Jdot, master.M, master.C, master.xdot,
            slave.J, slave.Jdot, slave.M, slave.C, slave.xdot, slave.v,
            xE, tau_h, tau_e, self.shape.kp, self.shape.kv, tau_n, self._damping(),
            self._mode, self._threshold,
        )  # fmt: skip
        status = decomposed_control(*args, -1.0, -1.0, out)
        if status < 0:  # close to a singularity: the smallest eigenvalue decides the damping
            damping = self.decomposition.inverse.damping
            lam1 = damping(master.J @ master.J.T) if status in (-1, -3) else -1.0
            lam2 = damping(slave.J @ slave.J.T) if status in (-2, -3) else -1.0
            status = decomposed_control(*args, lam1, lam2, out)
        a, b, c, d = self._splits
        return LawTorques(out[:a], out[a:b], out[b:c], out[c:d], out[d:], status == 1)
