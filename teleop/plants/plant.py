"""`Plant`: one arm's physics, advanced under a joint torque held over a step.

The simulator sees each arm only through this interface: it resets a plant to a joint
state, asks it for the external load at the current state (what the controller's
measurement of tau_e and the log need), and advances it under the control torque held
over a control interval (zero-order hold). The two arms are independent given their held
torques (the hand's force depends only on the master's state, the environment's only on
the slave's), so a pair is two plants; a later split into a master site and a slave site
gives each site its own plant.

Conventions (every implementation keeps them):

* q, v are in the coordinates of the arm's Pinocchio model (the controller's ``Robot``:
  ``nq``, ``nv``; a mimic joint's twin is the plant's business), in [rad], [rad/s].
* The works of a step are ``W = int tau^T v dt`` over the step [J], integrated by the
  plant's own scheme, so that ``E(t) - E(0) = W_control + W_external`` closes to the
  scheme's accuracy (``docs/energy.md``).
* A plant owns its state; the caller never writes into it except by :meth:`Plant.reset`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np


class ExternalLoad(NamedTuple):
    """A force from outside the loop acting on one arm.

    Attributes:
        tau: Joint torque (nv,) [N m], e.g. tau_h = J1^T f_h or tau_e = J2^T f_e, eq. (52).
        f: Task force on the position coordinates (k,) [N] where the source knows one
            (the environment's f_e, logged); None otherwise (the scripted hand).
    """

    tau: np.ndarray
    f: np.ndarray | None


#: The external force on an arm as a function of time t [s] and the arm's task kinematics
#: ``kin`` (anything with ``x`` [m], ``xdot`` [m/s], ``J`` and ``R`` (pose tasks, else None),
#: e.g. a ``RobotState`` or ``Robot.task_kinematics(q, v)``). The ONE place the hand's and
#: the walls' forces are computed (:mod:`teleop.plants.loads`).
ExternalForce = Callable[[float, Any], ExternalLoad]


class StepStart(NamedTuple):
    """What the control tick already computed at the plant's current state.

    Passed one way, from the simulator to :meth:`Plant.advance`, and only to a plant whose
    :attr:`Plant.model` is the model the tick updated (so M, C, g are the plant's own).

    Attributes:
        state: The arm's ``RobotState`` at the current (q, v) (M, C, g, task kinematics).
        load: The external load there (from :meth:`Plant.load`).
    """

    state: Any
    load: ExternalLoad


class PlantStep(NamedTuple):
    """The result of advancing a plant.

    Attributes:
        q: New joint configuration (nq,) [rad].
        v: New joint velocity (nv,) [rad/s].
        W_control: Work of the held control torque over the step, int tau^T v dt [J].
        W_external: Work of the external load over the step, int tau_ext^T v dt [J].
    """

    q: np.ndarray
    v: np.ndarray
    W_control: float
    W_external: float


class Energy(NamedTuple):
    """Kinetic and potential energy of an arm [J]."""

    kinetic: float
    potential: float


class Plant(ABC):
    """One arm's physics under a held joint torque; subclasses supply :meth:`step`.

    Args:
        external: The external force on this arm (None: none acts).

    Attributes:
        model: The Pinocchio ``Robot`` whose M, C, g this plant integrates, or None for a
            plant with physics of its own (e.g. MuJoCo). A :class:`StepStart` is only
            handed to a plant whose ``model`` is the robot the control tick updated.
    """

    model: Any = None

    def __init__(self, external: ExternalForce | None = None):
        self.external = external

    @abstractmethod
    def reset(self, q: np.ndarray, v: np.ndarray) -> None:
        """Set the current joint state (q [rad], v [rad/s])."""

    @abstractmethod
    def step(
        self, t: float, tau: np.ndarray, h: float, start: StepStart | None = None
    ) -> PlantStep:
        """Advance the current state by h [s] from time t [s] under the held torque tau.

        Args:
            t: Time at the start of the step [s].
            tau: Control joint torque (nv,) held over the step [N m].
            h: Step [s].
            start: The control tick's dynamics at the current state, if the step starts at a
                tick (an implementation may reuse them or ignore them).

        Returns:
            The new state (also the plant's current state from now on) and the step's works.
        """

    def advance(
        self,
        t: float,
        tau: np.ndarray,
        h: float,
        substeps: int = 1,
        start: StepStart | None = None,
    ) -> PlantStep:
        """``substeps`` steps of h [s] under the held torque tau: one control interval.

        ``start`` reaches the first step only. The works are summed over the steps [J].
        """
        out = self.step(t, tau, h, start)
        if substeps == 1:
            return out
        w_control, w_external = out.W_control, out.W_external
        for j in range(1, substeps):
            out = self.step(t + j * h, tau, h)
            w_control += out.W_control
            w_external += out.W_external
        return PlantStep(out.q, out.v, w_control, w_external)

    def load(self, t: float, kin: Any) -> ExternalLoad:
        """The external load [N m], [N] at time t [s] at the current state, kinematics ``kin``.

        The default evaluates :attr:`external` (zeros without one); a plant whose physics
        produce their own contact forces overrides this.
        """
        if self.external is not None:
            return self.external(t, kin)
        return ExternalLoad(np.zeros(kin.J.shape[1]), None)

    def energy(self, state: Any) -> Energy:
        """Kinetic and potential energy [J] at the current state.

        The default reads the tick's ``RobotState`` ``state`` (right when the plant's model
        is the controller's); a plant with its own model of the arm overrides this.
        """
        return Energy(state.kinetic_energy, state.potential_energy)
