"""Structural rank of an arm's task Jacobian: the task axes it can move at all.

An arm whose task Jacobian J(q) (eq. 6) is rank-deficient at every configuration (a planar
arm asked for ``xyz``: its z row is identically zero) can never follow the task: every tick
would be damped at the singularity. One singular configuration says nothing (q0 may be a
deliberate singular start); a rank below the task's dimension at every one of several random
configurations inside the joint limits does: the set of configurations where a Jacobian
loses rank is either everything or of measure zero, so random draws tell the two apart.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.configs.config_errors import where_note
from teleop.errors import DimensionError
from teleop.robot.robot import Robot
from teleop.robot.task_space import POSITION_SPECS

#: A singular value below this is zero [m/rad].
RANK_TOL = 1e-9
#: Random configurations drawn.
DRAWS = 8


class TaskRank(NamedTuple):
    """The largest rank of an arm's task Jacobian over random configurations.

    Attributes:
        rank: The largest rank seen.
        dim: The task's dimension m.
        dead: Labels of the task coordinates whose Jacobian row is zero at every draw.
        subtasks: The position tasks inside the task's axes in which the arm has full rank
            at some draw (``"xy"`` for a planar arm asked for ``xyz``), largest first.
    """

    rank: int
    dim: int
    dead: tuple[str, ...]
    subtasks: tuple[str, ...]

    @property
    def deficient(self) -> bool:
        """Whether the Jacobian is rank-deficient everywhere (structurally)."""
        return self.rank < self.dim


def task_rank(robot: Robot, draws: int = DRAWS, seed: int = 0) -> TaskRank:
    """The task Jacobian's rank at ``draws`` random configurations inside the joint limits.

    Joint coordinates are drawn uniformly in their limits ([-pi, pi] where a joint has
    none), from a generator of its own (the global random state is not touched).

    Args:
        robot: The arm, with its task.
        draws: Configurations to try.
        seed: Seed of the draws (the result is reproducible).
    """
    lim = robot.limits
    finite = np.isfinite(lim.angle_lower) & np.isfinite(lim.angle_upper)
    lo = np.where(finite, lim.angle_lower, -np.pi)
    hi = np.where(finite, lim.angle_upper, np.pi)
    rng = np.random.default_rng(seed)
    angles = [rng.uniform(lo, hi) for _ in range(draws)]
    jacobians = [robot.task_jacobian(robot.configuration(a)) for a in angles]
    labels = robot.task.labels
    rank = max(_rank(J) for J in jacobians)
    moving = np.any([np.abs(J).max(axis=1) > RANK_TOL for J in jacobians], axis=0)
    dead = tuple(label for label, moves in zip(labels, moving, strict=True) if not moves)
    subtasks = []
    for spec in sorted(POSITION_SPECS, key=len, reverse=True):
        if set(spec) <= set(labels):
            rows = [labels.index(a) for a in spec]
            if max(_rank(J[rows]) for J in jacobians) == len(spec):
                subtasks.append(spec)
    return TaskRank(rank, len(labels), dead, tuple(subtasks))


def check_task_rank(robot: Robot, which: str, source: str = "<dict>") -> None:
    """Refuse an arm that cannot move along some task axis at any configuration.

    Args:
        robot: The arm, with its task.
        which: ``"master"`` or ``"slave"``: a master must also be square in the task.
        source: Where the pair was given, for the message (:func:`where_note`).

    Raises:
        DimensionError: one line: the arm, the rank over the task's axes, the axes it
            cannot move and the tasks it can (for a master, those of dimension n1).
    """
    rank = task_rank(robot)
    if not rank.deficient:
        return
    task = robot.task
    cannot = f"along {', '.join(rank.dead)}" if rank.dead else "in some direction of them"
    fits = [t for t in rank.subtasks if which == "slave" or len(t) == robot.nv]
    if fits:
        others = f" (or {', '.join(fits[1:])})" if fits[1:] else ""
        way = f"choose --task {fits[0]}{others} (task.axes in a config)"
        way += ", with a master of as many joints" if which == "slave" else ""
    else:
        moves = f" (it can move {' or '.join(rank.subtasks)})" if rank.subtasks else ""
        way = f"choose another {which} arm: no task it can move{moves} has its {robot.nv} axes"
    raise DimensionError(
        f"{which} {robot.name!r}: its task Jacobian over the {rank.dim} axes of task "
        f"{task.spec!r} ({', '.join(task.labels)}) has rank {rank.rank} at every one of "
        f"{DRAWS} random configurations within its joint limits: it cannot move {cannot}; {way}"
        f"{where_note(source)}"
    )


def _rank(J: np.ndarray) -> int:
    return int(np.sum(np.linalg.svd(J, compute_uv=False) > RANK_TOL))
