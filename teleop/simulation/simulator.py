"""`Simulator`: both arms integrated with Pinocchio's forward dynamics, closed by the controller."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from teleop.control.teleop_controller import TeleopController
from teleop.environment.environment import Environment
from teleop.errors import ConfigError, listing
from teleop.jit.checks_kernel import all_finite
from teleop.operator.impedance_operator import ImpedanceOperator
from teleop.robot.robot import Robot
from teleop.simulation.integrators import INTEGRATORS, PairState, TickDynamics
from teleop.simulation.pair_dynamics import PairDynamics
from teleop.simulation.run_log import RunLog, log_columns


@dataclass(frozen=True)
class Divergence:
    """Why and when a run stopped early."""

    time_s: float
    cause: str


class Tick(NamedTuple):
    """What a control tick leaves for the physics steps that follow it."""

    tau1: np.ndarray
    tau2: np.ndarray
    cause: str | None
    dynamics: TickDynamics


@dataclass(frozen=True)
class RunResult:
    """A finished (or stopped) run.

    Attributes:
        log: One row per control tick.
        diverged: None, or when and why the run stopped.
        wall_clock_s: Time the run took [s].
    """

    log: RunLog
    diverged: Divergence | None
    wall_clock_s: float


class Simulator:
    """Integrates master and slave at the physics rate; the controller runs at the control rate.

    Torques are held between control ticks (zero-order hold). The cumulative works
    ``W = int tau^T v dt`` are integrated with the joint states by the same scheme, so that
    the energy balance ``E(t) - E(0) = W_ctrl + W_human + W_env`` closes to the
    integrator's accuracy. Integrators:

    * ``rk4`` (default, :class:`~teleop.simulation.integrators.RK4`): human and wall
      forces at every stage; the balance closes to about 1e-7 of the total work.
    * ``semi_implicit`` (:class:`~teleop.simulation.integrators.SemiImplicitEuler`): the
      step after a control tick reuses the tick's dynamics, so at equal rates the physics
      costs no Pinocchio pass of its own: the real-time choice; first order, the balance
      closes to about 1e-5 - 1e-4.

    Args:
        master, slave: The arms.
        controller: The control step.
        environment: Forces on the slave's end-effector (None: free space).
        operator: The scripted human on the master (None: hands off).
        control_rate_hz: Controller rate [Hz].
        physics_rate_hz: Integration rate [Hz], a multiple of the control rate.
        use_true_human_torque: Give the controller the true human torque (no observer).
        energy_limit_J: Kinetic energy [J] above which the run counts as diverged.
        integrator: ``"rk4"`` or ``"semi_implicit"`` (see above).
    """

    def __init__(
        self,
        master: Robot,
        slave: Robot,
        controller: TeleopController,
        environment: Environment | None = None,
        operator: ImpedanceOperator | None = None,
        control_rate_hz: float = 1000.0,
        physics_rate_hz: float = 1000.0,
        use_true_human_torque: bool = False,
        energy_limit_J: float = 1e3,
        integrator: str = "rk4",
    ):
        if integrator not in INTEGRATORS:
            raise ConfigError(
                f"integrator {integrator!r} is not known; integrators: {listing(INTEGRATORS)}"
            )
        ratio = physics_rate_hz / control_rate_hz
        if control_rate_hz <= 0 or ratio < 1 or abs(ratio - round(ratio)) > 1e-9:
            raise ConfigError(
                f"physics rate {physics_rate_hz} Hz must be a positive multiple of the control "
                f"rate {control_rate_hz} Hz"
            )
        self.master, self.slave = master, slave
        self.controller = controller
        self.environment = environment
        self.operator = operator
        self.dynamics = PairDynamics(master, slave, environment, operator)
        self.control_dt = 1.0 / control_rate_hz
        self.substeps = int(round(ratio))
        self.physics_dt = self.control_dt / self.substeps
        self.use_true_human_torque = use_true_human_torque
        self.energy_limit_J = energy_limit_J
        self.integrator = INTEGRATORS[integrator](self.dynamics)

    # --------------------------------------------------------------------- run
    def run(
        self,
        duration_s: float,
        q1: np.ndarray,
        q2: np.ndarray,
        v1: np.ndarray | None = None,
        v2: np.ndarray | None = None,
        progress: Callable[[float], None] | None = None,
        on_tick: Callable[[float, RunLog], None] | None = None,
    ) -> RunResult:
        """Simulate from (q1, v1), (q2, v2) for ``duration_s`` [s].

        Args:
            duration_s: Simulated time [s].
            q1: Master initial configuration.
            q2: Slave initial configuration.
            v1: Master initial velocity [rad/s] (default zero).
            v2: Slave initial velocity [rad/s] (default zero).
            progress: Called with the completed fraction every 500 ticks.
            on_tick: Called with (t, log) after every logged tick (a live view).
        """
        m, s = self.master, self.slave
        q1, q2 = m.check_q(q1).copy(), s.check_q(q2).copy()
        v1 = np.zeros(m.nv) if v1 is None else m.check_v(v1).copy()
        v2 = np.zeros(s.nv) if v2 is None else s.check_v(v2).copy()
        ticks = int(round(duration_s / self.control_dt))
        log = RunLog(log_columns(m.nv, s.nv, m.task_dim, len(m.task.position_rows)), ticks + 1)
        self.controller.start(q1, v1, q2, v2)
        if self.operator is not None:
            self.operator.start(self.controller.master_state.R)
        works = np.zeros(3)
        diverged = None
        start = time.perf_counter()
        for k in range(ticks + 1):
            t = k * self.control_dt
            tick = self._tick(t, q1, v1, q2, v2, works, log)
            cause = tick.cause
            if on_tick is not None:
                on_tick(t, log)
            if cause is None and k < ticks:
                state = PairState(q1, v1, q2, v2)
                for j in range(self.substeps):
                    start_dynamics = tick.dynamics if j == 0 else None
                    state = self.integrator.step(
                        t, state, tick.tau1, tick.tau2, self.physics_dt, works, start_dynamics
                    )
                    t += self.physics_dt
                q1, v1, q2, v2 = state
                if not (all_finite(q1, v1) and all_finite(q2, v2)):
                    cause = "non-finite joint state"
                    t = (k + 1) * self.control_dt
            if cause is not None:
                diverged = Divergence(time_s=t, cause=cause)
                break
            if progress is not None and k % 500 == 0:
                progress(t / max(duration_s, 1e-12))
        return RunResult(log, diverged, time.perf_counter() - start)

    def _tick(self, t, q1, v1, q2, v2, works, log) -> Tick:
        s1, s2 = self.master.update(q1, v1), self.slave.update(q2, v2)
        tau_h = self.dynamics.human(t, s1.x, s1.xdot, s1.J, s1.R)
        tau_e, f_e = self.dynamics.wall(s2.x, s2.xdot, s2.J)
        true_h = tau_h if self.use_true_human_torque else None
        if self.operator is not None:
            self.controller.set_clutch(self.operator.clutch_pressed(t))
        out = self.controller.control(s1, s2, tau_e, self.control_dt, true_h)
        e_kin = s1.kinetic_energy + s2.kinetic_energy
        e_pot = s1.potential_energy + s2.potential_energy
        m, s = self.master, self.slave
        flags_and_energies = np.array(
            [out.clutched, out.saturated, out.damped, e_kin, e_pot], dtype=float
        )
        log.append(
            np.array([t]),
            m.angles(q1),
            v1,
            s.angles(q2),
            v2,
            s1.task_coordinates,
            s2.task_coordinates,
            out.tau1,
            out.tau2,
            tau_h,
            out.tau_h_used,
            tau_e,
            f_e,
            out.xE,
            flags_and_energies,
            works,
        )
        cause = None
        if not all_finite(out.tau1, out.tau2):
            cause = "non-finite control torque (singular Jacobian?)"
        elif e_kin > self.energy_limit_J:
            cause = f"runaway kinetic energy {e_kin:.3g} J > limit {self.energy_limit_J:.3g} J"
        return Tick(out.tau1, out.tau2, cause, TickDynamics(s1, s2, tau_h, tau_e))


def terminal_progress(label: str = "simulating") -> Callable[[float], None] | None:
    """A one-line progress bar on stderr when it is a terminal, else None."""
    if not sys.stderr.isatty():
        return None

    def show(fraction: float) -> None:
        done = int(30 * min(fraction, 1.0))
        sys.stderr.write(f"\r{label} [{'#' * done}{'.' * (30 - done)}] {100 * fraction:5.1f}%")
        if fraction >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show
