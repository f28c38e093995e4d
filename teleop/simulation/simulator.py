"""`Simulator`: two plants (master, slave) and one controller, data flowing one way per tick.

Each control tick: the arms' states are updated with the controller's models, the
external loads are read from the plants, the controller computes the torques, the row is
logged, and each plant advances a control interval under its held torque (zero-order
hold). The arms are independent given the held torques, so the pair is two plants.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import numpy as np

from teleop.control.teleop_controller import TeleopController
from teleop.environment.environment import Environment
from teleop.errors import ConfigError, listing
from teleop.jit.checks_kernel import all_finite
from teleop.operator.impedance_operator import ImpedanceOperator
from teleop.plants.loads import EnvironmentLoad, HandLoad
from teleop.plants.pinocchio_plant import INTEGRATORS
from teleop.plants.plant import ExternalLoad, Plant, StepStart
from teleop.robot.robot import Robot
from teleop.simulation.log_layout import log_layout, object_pose_groups
from teleop.simulation.run_log import RunLog
from teleop.simulation.run_result import Divergence, RunResult
from teleop.sites.split_loop import SplitLoop

#: A stop request checked at every tick: a ``threading.Event`` or a callable returning True.
StopRequest = threading.Event | Callable[[], bool] | None


class Works(NamedTuple):
    """Cumulative works int tau^T v dt since the start [J]."""

    W_ctrl: float
    W_human: float
    W_env: float


class Tick(NamedTuple):
    """What a control tick hands on: the held torques, the plants' starts, a divergence."""

    tau1: np.ndarray
    tau2: np.ndarray
    start1: StepStart | None
    start2: StepStart | None
    cause: str | None


class Simulator:
    """Integrates master and slave at the physics rate; the controller runs at the control rate.

    The cumulative works ``W = int tau^T v dt`` come from the plants' steps, integrated by
    the same scheme as the states, so the energy balance ``E(t) - E(0) = W_ctrl + W_human
    + W_env`` closes to the integrator's accuracy. Pinocchio plants (``integrator``):

    * ``rk4`` (default, :class:`~teleop.plants.pinocchio_plant.RK4Plant`): the external
      forces at every stage; the balance closes to about 1e-7 of the total work.
    * ``semi_implicit`` (:class:`~teleop.plants.pinocchio_plant.SemiImplicitPlant`): the
      step after a tick reuses the tick's dynamics: the real-time choice; first order, the
      balance closes to about 1e-5 - 1e-4.

    Args:
        master, slave: The arms (the controller's models).
        controller: The control step.
        environment: Forces on the slave's end-effector (None: free space).
        operator: The scripted human on the master (None: hands off).
        control_rate_hz: Controller rate [Hz].
        physics_rate_hz: Integration rate [Hz], a multiple of the control rate.
        use_true_human_torque: Give the controller the true human torque (no observer).
        energy_limit_J: Kinetic energy [J] above which the run counts as diverged.
        integrator: ``"rk4"`` or ``"semi_implicit"`` (see above).
        plants: (master, slave) plants to use instead of Pinocchio plants built from the
            arms, ``integrator``, ``operator`` and ``environment``.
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
        plants: tuple[Plant, Plant] | None = None,
    ):
        if plants is None and integrator not in INTEGRATORS:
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
        self._split = isinstance(controller, SplitLoop)  # two sites, a link
        self.environment, self.operator = environment, operator
        self.control_dt = 1.0 / control_rate_hz
        self.substeps = int(round(ratio))
        self.physics_dt = self.control_dt / self.substeps
        self.use_true_human_torque = use_true_human_torque
        self.energy_limit_J = energy_limit_J
        self.integrator = integrator
        if plants is None:
            plant = INTEGRATORS[integrator]
            plants = (
                plant(master, None if operator is None else HandLoad(operator)),
                plant(slave, None if environment is None else EnvironmentLoad(environment)),
            )
        self.master_plant, self.slave_plant = plants
        # loose objects at the slave (MuJoCo plant): their poses are logged (pose_<name>)
        self._loose = tuple(getattr(self.slave_plant, "loose_objects", ()))

    def log_layout(self):
        """The layout of this simulator's log (:func:`log_layout`)."""
        m, s = self.master, self.slave
        energy = self.controller.energy_columns()  # works by term, null-space tank
        link = self.controller.log_groups() if self._split else ()
        poses = object_pose_groups(self._loose)
        k = len(m.task.position_rows)
        return log_layout(m.nv, s.nv, m.task_dim, k, energy, (*link, *poses))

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
        stop: StopRequest = None,
        log_folder: str | Path | None = None,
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
            stop: Checked after every logged tick (a ``threading.Event`` or a callable);
                when set, the run ends there with ``interrupted=True``, its log intact.
            log_folder: Where the log streams its rows (None: a temporary folder).
        """
        q1, v1, q2, v2 = self._start(q1, q2, v1, v2)
        stopped = _stop_check(stop)
        ticks = int(round(duration_s / self.control_dt))
        log = RunLog(self.log_layout(), log_folder)
        works = Works(0.0, 0.0, 0.0)
        diverged, interrupted = None, False
        start = time.perf_counter()
        for k in range(ticks + 1):
            t = k * self.control_dt
            tick = self._tick(t, q1, v1, q2, v2, works, log)
            if on_tick is not None:
                on_tick(t, log)
            cause = tick.cause
            if cause is None and k < ticks and stopped():
                interrupted = True
                break
            if cause is None and k < ticks:
                (q1, v1, q2, v2), works = self._interval(t, tick, works)
                if not (all_finite(q1, v1) and all_finite(q2, v2)):
                    cause, t = "non-finite joint state", (k + 1) * self.control_dt
            if cause is not None:
                diverged = Divergence(time_s=t, cause=cause)
                break
            if progress is not None and k % 500 == 0:
                progress(t / max(duration_s, 1e-12))
        log.flush()
        return RunResult(log, diverged, time.perf_counter() - start, interrupted)

    def _start(self, q1, q2, v1, v2):
        """Checked initial states; controller, operator and plants started there."""
        m, s = self.master, self.slave
        q1, q2 = m.check_q(q1).copy(), s.check_q(q2).copy()
        v1 = np.zeros(m.nv) if v1 is None else m.check_v(v1).copy()
        v2 = np.zeros(s.nv) if v2 is None else s.check_v(v2).copy()
        self.controller.start(q1, v1, q2, v2)
        if self.operator is not None:
            self.operator.start(self.controller.master_state.R)
        self.master_plant.reset(q1, v1)
        self.slave_plant.reset(q2, v2)
        return q1, v1, q2, v2

    def _interval(self, t: float, tick: Tick, works: Works):
        """Both plants over one control interval: the new state and the new works."""
        h, n = self.physics_dt, self.substeps
        a = self.master_plant.advance(t, tick.tau1, h, n, tick.start1)
        b = self.slave_plant.advance(t, tick.tau2, h, n, tick.start2)
        ctrl, human, env = works
        works = Works(ctrl + (a.W_control + b.W_control), human + a.W_external, env + b.W_external)
        return (a.q, a.v, b.q, b.v), works

    def _tick(self, t, q1, v1, q2, v2, works, log: RunLog) -> Tick:
        """Sense, control, log: one control tick at time t [s]."""
        s1, s2 = self.master.update(q1, v1), self.slave.update(q2, v2)
        load1 = self.master_plant.load(t, s1)
        load2 = self.slave_plant.load(t, s2)
        true_h = load1.tau if self.use_true_human_torque else None
        if self.operator is not None:
            self.controller.set_clutch(self.operator.clutch_pressed(t))
        out = self.controller.control(s1, s2, load2.tau, self.control_dt, true_h)
        e1, e2 = self.master_plant.energy(s1), self.slave_plant.energy(s2)
        e_kin = e1.kinetic + e2.kinetic
        scalars = np.array(
            [out.clutched, out.saturated, out.damped, e_kin, e1.potential + e2.potential, *works]
            + out.energy_row(),
            dtype=float,
        )
        f_e = np.zeros(len(s2.x)) if load2.f is None else load2.f
        log.append(
            np.array([t]),
            self.master.angles(q1),
            v1,
            self.slave.angles(q2),
            v2,
            s1.task_coordinates,
            s2.task_coordinates,
            out.tau1,
            out.tau2,
            load1.tau,
            out.tau_h_used,
            load2.tau,
            f_e,
            out.xE,
            scalars,
            *((self.controller.log_row(),) if self._split else ()),
            *((self.slave_plant.object_poses(),) if self._loose else ()),
        )
        cause = None
        if not all_finite(out.tau1, out.tau2):
            cause = "non-finite control torque (singular Jacobian?)"
        elif e_kin > self.energy_limit_J:
            cause = f"runaway kinetic energy {e_kin:.3g} J > limit {self.energy_limit_J:.3g} J"
        start1 = _start(self.master_plant, self.master, s1, load1)
        start2 = _start(self.slave_plant, self.slave, s2, load2)
        return Tick(out.tau1, out.tau2, start1, start2, cause)


def _start(plant: Plant, robot: Robot, state, load: ExternalLoad) -> StepStart | None:
    """The tick's dynamics for the plant's first step, if the plant integrates ``robot``."""
    return StepStart(state, load) if plant.model is robot else None


def _stop_check(stop: StopRequest) -> Callable[[], bool]:
    if stop is None:
        return lambda: False
    if hasattr(stop, "is_set"):
        return stop.is_set
    if callable(stop):
        return stop
    raise ConfigError(f"stop must be a threading.Event or a callable, got {type(stop).__name__}")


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
