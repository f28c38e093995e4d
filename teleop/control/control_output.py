"""`ControlOutput`: what one control step computed (torques, states, flags, energy books)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from teleop.decomposition.passive_decomposition import Decomposition, PassiveDecomposition
from teleop.robot.robot_state import RobotState


@dataclass(eq=False, slots=True)
class ControlOutput:
    """What one control step computed.

    Attributes:
        tau1: Master joint torque to apply (n1,) [N m], after saturation.
        tau2: Slave joint torque to apply (n2,) [N m], after saturation.
        tau_L: Locked-system force (m,) [N], eq. (35).
        tau_E: Shape-system force (m,) [N], eq. (32).
        tau_null: Projected null-space torque (n2,) [N m], eq. (37).
        tau_h_used: Human joint torque the controller used (estimate or true) [N m].
        xE: Coordination error x1 - x2 (m,) [m] (master mapped), eq. (34).
        master: The master's state (its own coordinates).
        slave: The slave's state.
        mapped_master: The master's state in the slave's task coordinates.
        saturated: Some torque hit the URDF's effort limit and was clipped.
        damped: Some task inverse was damped near a singularity.
        clutched: The clutch was pressed (slave holding, master free).
        works_J: Cumulative work of each term of the applied torques through this tick
            (len(TERMS),) [J] (:mod:`teleop.control.energy_terms`).
        null_tank_J: Level of the null-space tank H_null [J] (None: no tank).
        null_scale: The tank's factor on the null-space gradient torque (1: no tank).
    """

    tau1: np.ndarray
    tau2: np.ndarray
    tau_L: np.ndarray
    tau_E: np.ndarray
    tau_null: np.ndarray
    tau_h_used: np.ndarray
    xE: np.ndarray
    master: RobotState
    slave: RobotState
    mapped_master: RobotState
    saturated: bool = False
    damped: bool = False
    clutched: bool = False
    works_J: np.ndarray | None = None
    null_tank_J: float | None = None
    null_scale: float = 1.0
    decomposer: PassiveDecomposition | None = field(default=None, repr=False)
    _decomposition: Decomposition | None = field(default=None, repr=False)

    def with_master_side(
        self, tau1: np.ndarray, master: RobotState, xE: np.ndarray, saturated: bool
    ) -> ControlOutput:
        """This output with the master's side as another site applied it.

        ``dataclasses.replace(self, tau1=..., master=..., xE=..., saturated=...)``, built
        directly (a tenth of its cost, at every tick of a split run).
        """
        return ControlOutput(
            tau1, self.tau2, self.tau_L, self.tau_E, self.tau_null, self.tau_h_used, xE,
            master, self.slave, self.mapped_master, saturated, self.damped, self.clutched,
            self.works_J, self.null_tank_J, self.null_scale, self.decomposer,
            self._decomposition,
        )  # fmt: skip

    def with_slave_side(
        self, tau2: np.ndarray, tau_null: np.ndarray, slave: RobotState, xE: np.ndarray,
        saturated: bool,
    ) -> ControlOutput:  # fmt: skip
        """This output with the slave's side as another site (or layer) applied it.

        ``dataclasses.replace(self, tau2=..., tau_null=..., slave=..., xE=...,
        saturated=...)``, built directly; the full decomposition, if asked for, is formed at
        the output's states.
        """
        return ControlOutput(
            self.tau1, tau2, self.tau_L, self.tau_E, tau_null, self.tau_h_used, xE,
            self.master, slave, self.mapped_master, saturated, self.damped, self.clutched,
            self.works_J, self.null_tank_J, self.null_scale, self.decomposer,
        )  # fmt: skip

    def energy_row(self) -> list[float]:
        """The log's values of :meth:`TeleopController.energy_columns` for this tick."""
        works = self.works_J.tolist()
        return works if self.null_tank_J is None else works + [self.null_tank_J, self.null_scale]

    @property
    def decomposition(self) -> Decomposition:
        """The full decomposition at this state, computed on first access.

        The control step itself forms only what its torques need.
        """
        if self._decomposition is None:
            self._decomposition = self.decomposer.decompose(self.mapped_master, self.slave)
        return self._decomposition
