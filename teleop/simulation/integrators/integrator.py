"""Base class of the integrators: one physics step of both arms and of the three works."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np

from teleop.robot.robot_state import RobotState
from teleop.simulation.pair_dynamics import PairDynamics


class PairState(NamedTuple):
    """Joint positions and velocities of both arms (q [rad], v [rad/s])."""

    q1: np.ndarray
    v1: np.ndarray
    q2: np.ndarray
    v2: np.ndarray


class TickDynamics(NamedTuple):
    """What the control tick already computed at the step's start state.

    Attributes:
        master, slave: The updated states (M, C, g, ...) at (q, v).
        tau_h, tau_e: The human and environment joint torques there [N m].
    """

    master: RobotState
    slave: RobotState
    tau_h: np.ndarray
    tau_e: np.ndarray


class Integrator(ABC):
    """Advances the pair by one physics step under held control torques.

    The works ``W = int tau^T v dt`` (control, human, environment) are integrated with the
    states by the same scheme, so the energy balance closes to the scheme's accuracy.
    Subclasses supply :meth:`step`.

    Args:
        dynamics: The pair's equations of motion and external forces.
    """

    name: str

    def __init__(self, dynamics: PairDynamics):
        self.dynamics = dynamics

    @abstractmethod
    def step(
        self,
        t: float,
        state: PairState,
        tau1: np.ndarray,
        tau2: np.ndarray,
        h: float,
        works: np.ndarray,
        tick: TickDynamics | None = None,
    ) -> PairState:
        """The state after h [s] from ``state`` at time t [s]; adds the step's works [J].

        Args:
            t: Time at the start of the step [s].
            state: The start state.
            tau1: Master control torque held over the step [N m].
            tau2: Slave control torque held over the step [N m].
            h: Step [s].
            works: (W_ctrl, W_human, W_env) [J], updated in place.
            tick: The control tick's dynamics at ``state``, when the step starts at a tick.
        """
