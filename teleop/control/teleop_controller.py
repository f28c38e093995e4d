"""`TeleopController`: one control step of the decomposed bilateral loop."""

from __future__ import annotations

import numpy as np

from teleop.control.control_law import Law, LawTorques
from teleop.control.control_output import ControlOutput
from teleop.control.decomposed_control_law import StandardLaw
from teleop.control.energy_terms import (
    GRAVITY,
    LAW_TERMS,
    NULL_DAMPING,
    NULL_GRADIENT,
    OTHER,
    SATURATION,
    EnergyLedger,
    log_columns,
)
from teleop.control.gains import ShapeGains
from teleop.control.null_space_controller import NullSpaceController
from teleop.decomposition.passive_decomposition import Decomposition, PassiveDecomposition
from teleop.jit.saturation_kernel import clip_in_place
from teleop.mapping.workspace_mapping import WorkspaceMapping
from teleop.observer.human_torque_observer import HumanTorqueObserver
from teleop.robot.robot import Robot
from teleop.robot.robot_state import RobotState
from teleop.robot.task_space import task_error


class TeleopController:
    """Kinematics update, mapping, control law, observer, clutch and saturation.

    The law gives ``[tau1; tau2] = S^T [tau_L; tau_E]`` (S^T inverts eq. (29), S S_inv = I)
    and the null-space torque (37); the controller adds g to compensate gravity when the
    models have it and clips the torques to the URDF's effort limits. It keeps the energy
    books of the applied torques term by term (:class:`EnergyLedger`, ``docs/energy.md``) and
    feeds the null-space tank, if any, with the null-space torque's work. While the clutch is
    pressed the master only gets its gravity compensation (it moves freely) and the slave
    holds the task position it had when the clutch was pressed; on release the mapping
    re-latches, so the coordination error restarts at zero.

    Args:
        master: The master arm (square Jacobian in the task space).
        slave: The slave arm (n2 >= task dimension).
        decomposition: The decomposition (its mode picks the inverses).
        shape: Shape gains, eq. (32) (they also hold the slave while clutched).
        null_space: Null-space controller, eqs. (37)-(38), or None.
        observer: Human-torque observer, or None to use the true human torque.
        mapping: Master-to-slave workspace mapping (default: identity, absolute).
        saturate: Clip torques to the effort limits.
        law: The control law (:mod:`teleop.control.control_law`): default the compiled
            :class:`StandardLaw` with ``shape`` and ``null_space``; or a
            :class:`~teleop.control.ControlLaw` written in Python against the full
            :class:`Decomposition`.
    """

    def __init__(
        self,
        master: Robot,
        slave: Robot,
        decomposition: PassiveDecomposition,
        shape: ShapeGains,
        null_space: NullSpaceController | None = None,
        observer: HumanTorqueObserver | None = None,
        mapping: WorkspaceMapping | None = None,
        saturate: bool = True,
        law: Law | None = None,
    ):
        self.master, self.slave = master, slave
        self.decomposition = decomposition
        self.shape = shape
        self.null_space = null_space
        self.law = StandardLaw(shape, null_space) if law is None else law
        self.observer = observer
        self.mapping = mapping or WorkspaceMapping(master.task)
        self._limits = (
            (_limit_vector(master.limits.effort), _limit_vector(slave.limits.effort))
            if saturate
            else None
        )
        self._clutch_wanted = self._clutched = False
        self._hold: RobotState | None = None
        self.master_state: RobotState | None = None
        wrap = master.nq != master.nv or slave.nq != slave.nv
        self.energy = EnergyLedger(master.nv, slave.nv, wrap)

    def start(self, q1, v1, q2, v2) -> None:
        """Reset the observer and latch the mapping (relative anchoring) at the start."""
        s1, s2 = self.master.update(q1, v1), self.slave.update(q2, v2)
        self.master_state = s1
        if self.observer is not None:
            self.observer.reset(s1.v)
        self.mapping.start(s1, s2)
        self._clutch_wanted = self._clutched = False
        self.energy.start(self.master.angles(s1.q), self.slave.angles(s2.q))
        if self._tank is not None:
            self._tank.reset()

    def set_clutch(self, pressed: bool) -> None:
        """Press or release the clutch; it takes effect at the next control tick."""
        self._clutch_wanted = bool(pressed)

    def step(
        self, q1, v1, q2, v2, tau_e: np.ndarray, dt: float, tau_h_true: np.ndarray | None = None
    ) -> ControlOutput:
        """One control tick from joint states.

        Args:
            q1: Master joint configuration [rad].
            v1: Master joint velocity [rad/s].
            q2: Slave joint configuration [rad].
            v2: Slave joint velocity [rad/s].
            tau_e: Measured environment joint torque on the slave (n2,) [N m].
            dt: Control period [s] (the observer integrates over it).
            tau_h_true: True human joint torque; used when there is no observer.
        """
        s1, s2 = self.master.update(q1, v1), self.slave.update(q2, v2)
        return self.control(s1, s2, tau_e, dt, tau_h_true)

    def control(
        self,
        s1: RobotState,
        s2: RobotState,
        tau_e: np.ndarray,
        dt: float,
        tau_h_true: np.ndarray | None = None,
    ) -> ControlOutput:
        """One control tick from already updated states (see :meth:`step`)."""
        self.master_state = s1
        tau_e = np.asarray(tau_e, dtype=float)
        if self.observer is not None:
            tau_h = self.observer.update(s1, dt)
        elif tau_h_true is None:
            tau_h = np.zeros(self.master.nv)
        else:
            tau_h = np.asarray(tau_h_true, dtype=float)
        self._book_energy(s1, s2)
        self._update_clutch(s1, s2)
        s1m = self.mapping.apply(s1)
        xE = task_error(s1m.x, s1m.R, s2.x, s2.R)
        d = None
        if self._clutched:
            d = self.decomposition.decompose(s1m, s2)
            law = self._hold_torques(d, s2)
        else:
            law = self.law.evaluate(s1m, s2, xE, tau_h, tau_e, self.decomposition)
        tau1, tau2, saturated = self._apply(law, s1, s2)
        if self.observer is not None:
            self.observer.commit(tau1)
        tank = self._tank
        return ControlOutput(
            tau1, tau2, law.tau_L, law.tau_E, law.tau_null, tau_h, xE, s1, s2, s1m,
            saturated, law.damped, self._clutched, self.energy.works.copy(),
            None if tank is None else tank.level_J,
            1.0 if tank is None else tank.scale,
            self.decomposition, d,
        )  # fmt: skip

    def _apply(self, law: LawTorques, s1: RobotState, s2: RobotState):
        """(tau1, tau2, saturated): the law's torques with gravity compensation, clipped.

        Their terms (the law's, gravity, what was clipped off) are held for the energy books.
        """
        tau1, tau2 = law.tau1, law.tau2 + law.tau_null
        terms, n1 = self.energy.law_terms(law), len(tau1)
        if self._clutched:  # the hold is no term of the decomposed law
            terms[OTHER, n1:] = law.tau2
        if self.master.has_gravity:
            tau1, terms[GRAVITY, :n1] = tau1 + s1.g, s1.g
        if self.slave.has_gravity:
            tau2, terms[GRAVITY, n1:] = tau2 + s2.g, s2.g
        saturated = self._saturate(tau1, tau2)
        if saturated:  # the clipped-off torque, so that the terms add up to the applied
            terms[SATURATION] = np.concatenate((tau1, tau2)) - terms.sum(axis=0)
        self.energy.hold(terms)
        return tau1, tau2, saturated

    def energy_columns(self) -> tuple[tuple[str, str], ...]:
        """(name, unit) of the log's energy columns (:func:`log_columns`)."""
        return log_columns(self._tank is not None)

    @property
    def _tank(self):  # the null-space tank, or None
        return None if self.null_space is None else self.null_space.tank

    def _book_energy(self, s1: RobotState, s2: RobotState) -> None:
        """Book the last period's works; feed the null-space tank its torque's work."""
        interval = self.energy.advance(self.master.angles(s1.q), self.slave.angles(s2.q))
        if self._tank is not None:
            self._tank.book(interval[NULL_GRADIENT] + interval[NULL_DAMPING])

    def _hold_torques(self, d: Decomposition, s2: RobotState) -> LawTorques:
        """While clutched: master free, slave held (:meth:`_hold_torque`), null space on.

        Terms: the hold torque as ``other``, the null-space torque's two parts as in the law.
        """
        null = self.null_space
        n1, n2 = len(d.master.Jinv), len(s2.v)
        terms = np.zeros((len(LAW_TERMS), n1 + n2))
        if null is None:
            tau_null = np.zeros(n2)
        else:
            tau_n = null.gradient_torque(s2)
            tau_null = d.slave.null_torque(s2.v, tau_n, null.gains.damping)
            grad = terms[NULL_GRADIENT, n1:] = d.slave.null_torque(s2.v, tau_n, np.zeros(1))
            damp = terms[NULL_DAMPING, n1:] = tau_null - grad
            if null.tank is not None:
                tau_null = null.tank.scaled(terms[NULL_GRADIENT, n1:], damp, s2.v)
        zeros = np.zeros(len(d.xE))
        tau2 = self._hold_torque(s2, d)
        return LawTorques(np.zeros(n1), tau2, zeros, zeros.copy(), tau_null, d.damped, terms)

    def _update_clutch(self, s1: RobotState, s2: RobotState) -> None:
        if self._clutch_wanted and not self._clutched:
            self._hold = s2
        elif self._clutched and not self._clutch_wanted:
            self.mapping.latch(s1, s2)
        self._clutched = self._clutch_wanted

    def _hold_torque(self, s2: RobotState, d: Decomposition) -> np.ndarray:
        """Task-space PD that holds the slave where the clutch found it [N m].

        The shape gains rescaled from the shape inertia to the slave's own task inertia,
        diag(M2b) / diag(M_E): the slave holds with the shape system's natural frequency.
        """
        h = self._hold
        error = task_error(h.x, h.R, s2.x, s2.R)
        ratio = np.diag(d.slave.Mb) / np.diag(d.M_E)
        return s2.J.T @ (ratio * (self.shape.kp * error - self.shape.kv * s2.xdot))

    def _saturate(self, tau1: np.ndarray, tau2: np.ndarray) -> bool:
        """Clip both torques to the effort limits in place; whether any was clipped."""
        if self._limits is None:
            return False
        e1, e2 = self._limits
        return clip_in_place(tau1, e1) | clip_in_place(tau2, e2)


def _limit_vector(effort) -> np.ndarray:
    """Effort limits as a contiguous float vector [N m] (inf where the URDF gives none)."""
    return np.ascontiguousarray(effort, dtype=float)
