"""The log layouts of a site's run folder (docs/network.md).

Each site logs its own arm and its end of the link, one row per control tick; ``teleop
merge`` joins the two into a run's log (:mod:`teleop.net.merge`). Both layouts start with
``t`` (the tick's time k T, the clock its packets are stamped with [s]) and ``t_wall``
(wall-clock time of the tick since tick 0 [s]), and end with the link columns: ``W_port``
(energy the site put into the link at its port so far [J]: master -f1 . xdot1 dt, slave
f1_held . xdot1_used dt), ``E_pc``, ``H`` (the site's passivity dissipation and tank level
[J]), ``rx_seq`` and ``rx_stamp`` (sequence number and sender's stamp of the newest packet,
-1 and nan before the first), ``link_state`` (0 connecting, 1 up, 2 degraded, 3 lost) and
``gain`` (the watchdog's feedback gain). A slave site on a MuJoCo plant with loose objects
logs their poses after them, as ``teleop run`` does (``pose_<name>``,
:func:`~teleop.simulation.log_layout.object_pose_groups`).
"""

from __future__ import annotations

from collections.abc import Sequence

from teleop.simulation.log_layout import Group, LogLayout, object_pose_groups

_LINK = [
    ("W_port", "J"),
    ("E_pc", "J"),
    ("H", "J"),
    ("rx_seq", "1"),
    ("rx_stamp", "s"),
    ("link_state", "1"),
    ("gain", "1"),
]


def _layout(vectors, scalars, k: int, extra=()) -> LogLayout:
    groups = [Group("t", 1, "s", scalar=True), Group("t_wall", 1, "s", scalar=True)]
    groups += [Group(name, size, unit) for name, size, unit in vectors]
    groups += [Group(name, 1, unit, scalar=True) for name, unit in scalars + _LINK]
    groups += [Group(name, size, unit) for name, size, unit in extra]
    return LogLayout(tuple(groups), k)


def master_layout(n1: int, m: int, k: int) -> LogLayout:
    """The master site's columns: its arm, the hand, the estimate and the task forces."""
    task = "m, rad" if m > k else "m"
    force = "N" if m == k else "N, N m"
    vectors = [
        ("q1", n1, "rad"),
        ("dq1", n1, "rad/s"),
        ("x1", m, task),
        ("tau1", n1, "N m"),
        ("tau_h", n1, "N m"),
        ("tau_h_hat", n1, "N m"),
        ("f1_rx", m, force),
        ("f1_k", m, force),
    ]
    scalars = [
        ("clutch", "1"),
        ("saturated", "1"),
        ("E_kin", "J"),
        ("E_pot", "J"),
        ("W_ctrl", "J"),
        ("W_human", "J"),
    ]
    return _layout(vectors, scalars, k)


def slave_layout(n2: int, m: int, k: int, objects: Sequence[str] = ()) -> LogLayout:
    """The slave site's columns: its arm, the environment, the master it saw, the objects.

    ``objects``: the names of the plant's loose objects, whose poses end the row.
    """
    task = "m, rad" if m > k else "m"
    vectors = [
        ("q2", n2, "rad"),
        ("dq2", n2, "rad/s"),
        ("x2", m, task),
        ("tau2", n2, "N m"),
        ("tau_e", n2, "N m"),
        ("f_e", k, "N"),
        ("xE_delayed", m, task),
        ("x1_rx", k, "m"),
    ]
    scalars = [
        ("clutch", "1"),
        ("saturated", "1"),
        ("damped", "1"),
        ("E_kin", "J"),
        ("E_pot", "J"),
        ("W_ctrl", "J"),
        ("W_env", "J"),
    ]
    return _layout(vectors, scalars, k, object_pose_groups(objects))
