"""``teleop inspect URDF``: the first thing to run on a new robot."""

from __future__ import annotations

import argparse

import numpy as np

from teleop.cli.commands import add_command
from teleop.robot.loading import load_robot
from teleop.robot.robot import Robot
from teleop.robot.task_space import TASK_SPECS


def add_parser(sub) -> None:
    """Register ``inspect`` on the sub-command parser."""
    p = add_command(sub, "inspect")
    p.add_argument("urdf", help="URDF path, shipped URDF name, or example-robot-data name")
    p.add_argument("--frame", default=None, help="end-effector frame (default: 'ee' or last)")
    p.add_argument(
        "--task",
        default="xyz",
        help=f"task axes: {', '.join(TASK_SPECS)} (pose: position and orientation)",
    )
    p.add_argument("--q", type=float, nargs="+", default=None, help="joint configuration")
    p.add_argument("--no-gravity", action="store_true", help="zero the model's gravity")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Load the robot and print its report."""
    robot = load_robot(args.urdf, frame=args.frame, task=args.task, gravity=not args.no_gravity)
    q = robot.reference_q if args.q is None else robot.check_q(args.q)
    print(report(robot, q))
    return 0


def report(robot: Robot, q: np.ndarray) -> str:
    """A plain-text report of a robot at configuration q."""
    m = robot.model
    lim = robot.limits
    lines = [
        f"robot {robot.name!r}: nq = {robot.nq}, nv = {robot.nv}, source "
        f"{robot.source.path if robot.source else '-'}",
        f"end-effector frame {robot.frame!r}, task {robot.task.spec!r} "
        f"(dim {robot.task_dim}), gravity {'on' if robot.has_gravity else 'off'}",
        "",
        "joints:  name  type  lower [rad]  upper [rad]  velocity [rad/s]  effort [N m]",
    ]
    for name in robot.joint_names:
        joint = m.joints[m.getJointId(name)]
        iq, iv = joint.idx_q, joint.idx_v
        lines.append(
            f"  {name:28s} {joint.shortname():28s} {lim.lower[iq]:9.4g} "
            f"{lim.upper[iq]:9.4g} {lim.velocity[iv]:9.4g} {lim.effort[iv]:9.4g}"
        )
    lines += ["", "bodies:  joint  mass [kg]"]
    lines += [f"  {m.names[j]:28s} {m.inertias[j].mass:.6g}" for j in range(1, m.njoints)]
    lines += ["", "frames: " + ", ".join(f.name for f in m.frames)]
    st = robot.update(q)
    with np.printoptions(precision=6, suppress=True, linewidth=110):
        lines += [
            "",
            f"at q = {q}",
            f"M(q) [kg m^2] =\n{st.M}",
            f"x(q) [m] = {st.x}",
            f"J(q) [m/rad] =\n{st.J}",
            f"g(q) [N m] = {st.g}",
        ]
    return "\n".join(lines)
