"""Checks of a received packet's values before they reach a controller (docs/network.md).

A packet that is authentic may still carry values no arm can have (a sender's bug, or a link
without a key). Each receiver checks the flat payload of its packets, as the wire holds it,
against bounds derived once from the master arm's model and the config:

- every value finite (else ``non_finite``);
- state packets: joint positions within the URDF's limits widened by POSITION_MARGIN plus
  RANGE_MARGIN of the joint's range (a simulated arm is not stopped at its URDF's limits:
  a fast operator path takes the paper's phantom 0.5 rad past them), velocities
  within VELOCITY_FACTOR times the URDF's velocity limits, the kinetic energy 1/2 v^T M v
  within the config's ``energy_limit_J``, M symmetric positive definite and within the arm's
  masses and lengths, C, g, J, Jdot and the potential energy within bounds of the same
  (MODEL_FACTOR of slack), xdot = J v, R a rotation, tau_h within EFFORT_FACTOR times the
  effort limits, the clutch 0 or 1, the passivity value >= 0 (a tank's packet <= its
  ``max_J``), the stamp at most STAMP_MAX_S;
- force packets: |f1| within FORCE_PER_EFFORT times the largest effort limit, the passivity
  value as above.

Anything else is ``out_of_range``. The bounds are loose on purpose (they refuse what cannot
be, never what a run does: ``tests/test_link_packet_checks.py`` passes every packet of the
shipped configs' split runs).
"""

from __future__ import annotations

import numpy as np

from teleop.configs.config_types import MAX_DURATION_S
from teleop.jit import packet_check_kernel as k
from teleop.link.packet import PacketLayout

POSITION_MARGIN = 0.1  # beyond the URDF's position limits [rad or m], plus:
RANGE_MARGIN = 0.25  # this share of the joint's range beyond each limit
UNBOUNDED_POSITION = 1e4  # |q| of a coordinate without limits [rad or m]
VELOCITY_FACTOR = 2.0  # times the URDF's velocity limits
UNBOUNDED_VELOCITY = 1e3  # |v| of a joint without a velocity limit [rad/s]
EFFORT_FACTOR = 10.0  # |tau_h| within this many times the effort limits
UNBOUNDED_EFFORT = 1e4  # |tau_h| of a joint without an effort limit [N m]
FORCE_PER_EFFORT = 1e3  # |f1| <= this [1/m] x the largest effort limit [N m]
UNBOUNDED_FORCE = 1e5  # |f1| bound of a master without effort limits [N]
MODEL_FACTOR = 10.0  # slack of the bounds from the arm's masses and lengths
ENERGY_MAX_J = 1e6  # a passivity value (TDPA: the energy through a port) [J]
STAMP_MAX_S = MAX_DURATION_S + 1.0  # a sender's tick time [s]
_RELATIVE_TOL = 1e-6  # M = M^T, xdot = J v, R R^T = I to this (relative)


def arm_scales(robot) -> tuple[float, float, float]:
    """(reach [m], inertia bound [kg m^2], gravity torque bound [N m]) of an arm's model.

    The reach bounds the distance of any of its points from the world origin: the sum of
    its joint offsets and the task frame's (each prismatic joint adds its travel).
    """
    model = robot.dynamics_model
    reach = sum(np.linalg.norm(p.translation) for p in model.jointPlacements[1:])
    frame = model.frames[model.getFrameId(robot.frame)]
    reach += np.linalg.norm(frame.placement.translation)
    for joint in model.joints[1:]:
        if "Prismatic" in joint.shortname() or joint.shortname()[-2:-1] == "P":
            i = joint.idx_q
            reach += np.max(np.abs(model.upperPositionLimit[i : i + joint.nq]), initial=0.0)
    reach = max(float(reach), 1e-3) if np.isfinite(reach) else 1e3
    mass = sum(i.mass for i in model.inertias)
    inertia = sum(i.mass * reach**2 + np.trace(i.inertia) for i in model.inertias)
    inertia += float(np.sum(model.armature))
    gravity = float(np.linalg.norm(model.gravity.linear)) * mass * reach
    return reach, float(inertia), gravity


def _bound(limit: np.ndarray, factor: float, unbounded: float) -> np.ndarray:
    """The bound ``factor`` x |limit|, or ``unbounded`` where there is no limit."""
    out = factor * np.abs(np.asarray(limit, float))
    out[~np.isfinite(out)] = unbounded
    return out


def energy_bound(passivity: str, tank_max_J: float | None) -> float:
    """The largest passivity value a packet may carry [J] (a tank's packet: its max_J)."""
    if passivity == "tank" and tank_max_J is not None:
        return float(tank_max_J) * (1.0 + 1e-9)
    return ENERGY_MAX_J


class StateChecks:
    """The checks of a master state packet's payload (module docstring), in one compiled call.

    Args:
        layout: The state packets' layout (:func:`teleop.sites.layouts.state_layout`).
        robot: The master arm.
        energy_max_J: The largest passivity value (:func:`energy_bound`) [J].
        energy_limit_J: The config's runaway kinetic energy [J].
    """

    def __init__(self, layout: PacketLayout, robot, energy_max_J: float, energy_limit_J: float):
        slices = layout.slices()
        self.starts = np.array([slices[name].start for name, _ in layout.fields] + [layout.size])
        self.nv, self.m = robot.nv, robot.task_dim
        lim = robot.limits
        lo, hi = np.array(lim.lower, float), np.array(lim.upper, float)
        with np.errstate(invalid="ignore"):  # (inf - inf where a joint has no limits)
            margin = POSITION_MARGIN + RANGE_MARGIN * (hi - lo)
        self.q_lo = np.where(np.isfinite(margin), lo - margin, -UNBOUNDED_POSITION)
        self.q_hi = np.where(np.isfinite(margin), hi + margin, UNBOUNDED_POSITION)
        self.v_max = _bound(lim.velocity, VELOCITY_FACTOR, UNBOUNDED_VELOCITY)
        self.tau_max = _bound(lim.effort, EFFORT_FACTOR, UNBOUNDED_EFFORT)
        reach, inertia, gravity = arm_scales(robot)
        bounds = np.empty(9)
        bounds[k.X_MAX] = reach + POSITION_MARGIN  # no point of the arm is farther away
        bounds[k.J_MAX] = MODEL_FACTOR * max(reach, 1.0)  # |J|; |Jdot| per sum |v|
        bounds[k.M_MAX] = MODEL_FACTOR * inertia + 1e-9
        bounds[k.C_PER_V] = MODEL_FACTOR * inertia * max(1.0, 1.0 / reach)  # |C| per sum |v|
        bounds[k.G_MAX] = MODEL_FACTOR * gravity + 1e-9  # |g| [N m], |potential energy| [J]
        bounds[k.E_MAX], bounds[k.KINETIC_MAX] = energy_max_J, energy_limit_J
        bounds[k.STAMP_MAX], bounds[k.TOL] = STAMP_MAX_S, _RELATIVE_TOL
        self.bounds = bounds

    def __call__(self, payload: np.ndarray, stamp: float) -> str | None:
        """None, or why the payload is refused: ``non_finite`` or ``out_of_range``."""
        fault = k.state_fault(
            payload, self.starts, self.nv, self.m, self.q_lo, self.q_hi, self.v_max,
            self.tau_max, self.bounds, stamp,
        )  # fmt: skip
        return _REASONS[fault]


class ForceChecks:
    """The checks of a task force packet's payload: f1 (m,) [N], then the passivity value [J].

    Args:
        robot: The master arm (its effort limits bound the force).
        energy_max_J: The largest passivity value (:func:`energy_bound`) [J].
    """

    def __init__(self, robot, energy_max_J: float):
        effort = np.asarray(robot.limits.effort, float)
        finite = effort[np.isfinite(effort)]
        self.f_max = FORCE_PER_EFFORT * finite.max() if finite.size else UNBOUNDED_FORCE
        self.energy_max_J = energy_max_J

    def __call__(self, payload: np.ndarray, stamp: float) -> str | None:
        """None, or why the payload is refused: ``non_finite`` or ``out_of_range``."""
        return _REASONS[k.force_fault(payload, self.f_max, self.energy_max_J, STAMP_MAX_S, stamp)]


_REASONS = {k.OK: None, k.NON_FINITE: "non_finite", k.OUT_OF_RANGE: "out_of_range"}
