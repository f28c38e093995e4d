"""The extension point of the control step: which law turns a tick's inputs into torques.

:class:`TeleopController` calls ``law.evaluate(...)`` once per tick. Two kinds:

* :class:`~teleop.control.decomposed_control_law.StandardLaw` (the default): the shape (32),
  locked (35) and null-space (37) laws as one compiled call that forms only what they need.
* A subclass of :class:`ControlLaw`: a law written in Python against the full
  :class:`~teleop.decomposition.Decomposition` (every named block, from the same kernels).

The choice is explicit (the controller's ``law`` argument); nothing falls back from one to
the other. Example, the standard law with viscous damping added to the locked system
(see ``docs/control_laws.md``)::

    class LockedDamping(ControlLaw):
        def __init__(self, shape: ShapeGains, damping: float):
            self.shape, self.damping = shape, damping  # damping [N s/m]

        def torques(self, d: Decomposition, inputs: LawInputs) -> LawTorques:
            _, tau_fE = d.split_forces(inputs.tau_h, inputs.tau_e)            # (28)-(29)
            tau_E = d.C_EL @ d.xL_dot - self.shape.kv * d.xE_dot - self.shape.kp * d.xE - tau_fE
            tau_L = d.C_LE @ d.xE_dot - self.damping * d.xL_dot
            return self.realize(d, tau_L, tau_E)

    law = LockedDamping(shape, 2.0)
    controller = TeleopController(master, slave, decomposition, shape, law=law)
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np

from teleop.decomposition.passive_decomposition import Decomposition, PassiveDecomposition
from teleop.robot.robot_state import RobotState


class LawInputs(NamedTuple):
    """What a law sees at one tick.

    Attributes:
        master: Master state, mapped into the slave's task coordinates.
        slave: Slave state.
        xE: Coordination error x1 - x2 (m,) [m] (and [rad] for a pose), eq. (34).
        tau_h: Human joint torque the controller uses, estimated or true (n1,) [N m].
        tau_e: Environment joint torque on the slave (n2,) [N m].
    """

    master: RobotState
    slave: RobotState
    xE: np.ndarray
    tau_h: np.ndarray
    tau_e: np.ndarray


class LawTorques(NamedTuple):
    """Torques of one tick before gravity compensation and saturation.

    Attributes:
        tau1: Master joint torque (n1,) [N m], the master rows of S^T [tau_L; tau_E].
        tau2: Slave joint torque (n2,) [N m], the slave rows (without the null-space term).
        tau_L: Locked force (m,) [N], eq. (35) for the standard law.
        tau_E: Shape force (m,) [N], eq. (32) for the standard law.
        tau_null: Projected null-space torque (n2,) [N m], eq. (37), added to the slave's.
        damped: Some task inverse was damped near a singularity.
        terms: Joint torques of the law's terms (len(LAW_TERMS), n1 + n2) [N m] that add up
            to [tau1; tau2 + tau_null] (:mod:`teleop.control.energy_terms`; or all
            len(TERMS) rows, the others zero), or None: the energy books then hold the
            law's torque as one term, ``other``.
    """

    tau1: np.ndarray
    tau2: np.ndarray
    tau_L: np.ndarray
    tau_E: np.ndarray
    tau_null: np.ndarray
    damped: bool
    terms: np.ndarray | None = None


class Law(ABC):
    """What the controller calls once per tick (the fields of :class:`LawInputs` as arguments)."""

    @abstractmethod
    def evaluate(
        self,
        master: RobotState,
        slave: RobotState,
        xE: np.ndarray,
        tau_h: np.ndarray,
        tau_e: np.ndarray,
        decomposer: PassiveDecomposition,
    ) -> LawTorques:
        """The tick's torques (``decomposer`` gives the mode and the singular threshold)."""


class ControlLaw(Law):
    """Base of a law written in Python against the full decomposition (see the module).

    Subclasses implement :meth:`torques`; every tick then costs a full decomposition
    (all blocks, from the compiled kernels) and the subclass's own numpy.
    """

    def evaluate(self, master, slave, xE, tau_h, tau_e, decomposer) -> LawTorques:
        """Decompose at the two states, then :meth:`torques`."""
        inputs = LawInputs(master, slave, xE, tau_h, tau_e)
        return self.torques(decomposer.decompose(master, slave), inputs)

    @abstractmethod
    def torques(self, d: Decomposition, inputs: LawInputs) -> LawTorques:
        """The tick's torques from the decomposition ``d`` at the inputs' states."""

    @staticmethod
    def realize(
        d: Decomposition, tau_L: np.ndarray, tau_E: np.ndarray, tau_null: np.ndarray | None = None
    ) -> LawTorques:
        """The :class:`LawTorques` of locked and shape forces and a null-space torque.

        Args:
            d: The decomposition the forces were computed on.
            tau_L: Locked force (m,) [N]; with tau_E realized as S^T [tau_L; tau_E] [N m].
            tau_E: Shape force (m,) [N].
            tau_null: Projected null-space torque (n2,) [N m] (default none).
        """
        tau1, tau2 = d.joint_torques(tau_L, tau_E)
        tau_null = np.zeros(len(tau2)) if tau_null is None else tau_null
        return LawTorques(tau1, tau2, tau_L, tau_E, tau_null, d.damped)
