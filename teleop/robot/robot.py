"""`Robot`: one arm's state update and dynamics, what a control step needs of it.

What the arm is (model, frame, sizes, joint coordinates, state checks) is
:class:`~teleop.robot.robot_model.RobotModel`; loading, joint locking and mimic handling live
in :mod:`teleop.robot.robot_builder`, display models in :mod:`teleop.viz.robot_display`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from teleop.jit.checks_kernel import all_finite
from teleop.jit.dynamics_kernel import inertia_solve
from teleop.robot.robot_model import RobotModel
from teleop.robot.robot_state import RobotState
from teleop.robot.state_checks import state_error
from teleop.robot.task_space import TaskSpace

__all__ = ["Robot", "TaskKinematics"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class TaskKinematics(NamedTuple):
    """End-effector task position x [m], velocity xdot, Jacobian J, orientation R (pose)."""

    x: np.ndarray
    xdot: np.ndarray
    J: np.ndarray
    R: np.ndarray | None = None


class Robot(RobotModel):
    """One arm, with its dynamics and task kinematics at a state, all from Pinocchio.

    :meth:`update` computes, for one state and in one kinematics pass, everything a control
    step needs (M, C, g, x, J, Jdot); each single getter (:meth:`mass_matrix`, ...) runs
    only the Pinocchio pass of what it returns. Build one with :meth:`from_urdf` or
    :meth:`from_example_robot_data`; the attributes are :class:`RobotModel`'s.
    """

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
        """Load a robot from a URDF file or a shipped URDF's name: see :func:`robot_from_urdf`."""
        from teleop.robot.robot_builder import robot_from_urdf

        return robot_from_urdf(
            path, frame, task, locked_joints=locked_joints, gravity=gravity, name=name
        )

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
        """Load an ``example-robot-data`` robot: see :func:`robot_from_example_robot_data`."""
        from teleop.robot.robot_builder import robot_from_example_robot_data

        return robot_from_example_robot_data(
            name, frame, task, locked_joints=locked_joints, gravity=gravity
        )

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

        Raises:
            DimensionError: q or v of the wrong length.
            NonFiniteStateError: q or v holds a NaN or an infinity.
        """
        q = np.asarray(q, dtype=float)  # check_q and check_v in one compiled call
        v = np.zeros(self._nv) if v is None else np.asarray(v, dtype=float)
        if q.shape != (self._nq,) or v.shape != (self._nv,) or not all_finite(q, v):
            raise state_error(self, q, v)
        tw = self._twin
        qd, vd = (q, v) if tw is None else tw.expand(q, v)
        model, data, fid = self._dyn_model, self._dyn_data, self._fid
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
            g = None if g is None else tw.force(g)
        g = np.zeros(self._nv) if g is None else g
        return RobotState(q, v, M, C, g, x, xdot, J, Jdot, R, 0.0 if U is None else U)

    # ------------------------------ single getters (one pass each, inputs checked)
    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Joint-space inertia M(q) [kg m^2], full symmetric (one ``crba``)."""
        M = pin.crba(self._dyn_model, self._dyn_data, self._checked(q)[0])
        return M if self._twin is None else self._twin.congruent(M)

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Coriolis matrix C(q, v) [kg m^2/s], Pinocchio's, so that Mdot = C + C^T."""
        C = pin.computeCoriolisMatrix(self._dyn_model, self._dyn_data, *self._checked(q, v))
        return C if self._twin is None else self._twin.congruent(C)

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """Generalized gravity g(q) [N m] (one ``computeGeneralizedGravity``)."""
        qd = self._checked(q)[0]
        if not self._gravity_on:
            return np.zeros(self._nv)
        g = pin.computeGeneralizedGravity(self._dyn_model, self._dyn_data, qd)
        return g if self._twin is None else self._twin.force(g)

    def potential_energy(self, q: np.ndarray) -> float:
        """Gravitational potential energy [J], the one :meth:`update` gives; 0 without gravity."""
        qd = self._checked(q)[0]
        if not self._gravity_on:
            return 0.0
        return pin.computePotentialEnergy(self._dyn_model, self._dyn_data, qd)

    def task_position(self, q: np.ndarray) -> np.ndarray:
        """Task position x(q) (task_dim,) [m], eq. (5) (forward kinematics of one frame)."""
        model, data = self._dyn_model, self._dyn_data
        pin.forwardKinematics(model, data, self._checked(q)[0])
        return pin.updateFramePlacement(model, data, self._fid).translation[self._xrows]

    def task_jacobian(self, q: np.ndarray) -> np.ndarray:
        """Task Jacobian J(q) (task_dim, nv) [m/rad], eq. (6) (one frame Jacobian)."""
        model, data = self._dyn_model, self._dyn_data
        J = pin.computeFrameJacobian(model, data, self._checked(q)[0], self._fid, _LWA)[self._rows]
        return J if self._twin is None else self._twin.columns(J)

    def task_jacobian_dot(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Time derivative Jdot(q, v) (task_dim, nv) of the task Jacobian along v [m/(rad s)].

        Linear in v: ``task_jacobian_dot(q, e_k)`` is dJ/dq_k.
        """
        model, data, fid = self._dyn_model, self._dyn_data, self._fid
        pin.computeJointJacobiansTimeVariation(model, data, *self._checked(q, v))
        pin.updateFramePlacement(model, data, fid)
        Jdot = pin.getFrameJacobianTimeVariation(model, data, fid, _LWA)[self._rows]
        return Jdot if self._twin is None else self._twin.columns(Jdot)

    def task_kinematics(self, q: np.ndarray, v: np.ndarray) -> TaskKinematics:
        """Task position x [m], velocity xdot [m/s] and Jacobian J: what a contact needs.

        One joint-Jacobian pass, cheaper than :meth:`update`; used by the simulator's inner
        loop, so q (nq,) and v (nv,) are not checked.
        """
        model, data, fid = self._dyn_model, self._dyn_data, self._fid
        pin.computeJointJacobians(model, data, self._expand(q, v)[0])
        placement = pin.updateFramePlacement(model, data, fid)
        J = pin.getFrameJacobian(model, data, fid, _LWA)[self._rows]
        J = J if self._twin is None else self._twin.columns(J)
        R = placement.rotation if self._pose else None
        return TaskKinematics(placement.translation[self._xrows], J @ v, J, R)

    def forward_dynamics(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint acceleration qdd [rad/s^2] solving M qdd + C v + g = tau, eq. (1).

        M from ``crba`` and C v + g from ``nonLinearEffects`` (RNEA), solved by Cholesky;
        the same for models with mimic joints (which Pinocchio's ABA rejects), reduced from
        the twin. The simulator's inner loop: q (nq,), v (nv,), tau (nv,) are not checked.
        """
        tw, model, data = self._twin, self._dyn_model, self._dyn_data
        qd, vd = self._expand(q, v)
        M = pin.crba(model, data, qd)
        nle = pin.nonLinearEffects(model, data, qd, vd)
        if tw is not None:
            M, nle = tw.congruent(M), tw.force(nle)
        return inertia_solve(M, tau - nle)
