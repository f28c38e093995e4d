"""The paper's Figs. 4-9 in kind, an energy figure, and a split run's link figures.

The figures are plain ``matplotlib.figure.Figure`` objects saved to PNG: no pyplot, so
importing this module selects no backend and leaves the caller's matplotlib state alone.
The number of position coordinates comes from the log's layout (``layout.json``). A log
with link columns (a run with ``[link]``, ``docs/delay.md``) gets two more figures; a log
without them gets exactly the figures above. What they draw is read from the log in one
pass over its chunks (:class:`~teleop.viz.plot_data.PlotData`): the memory does not grow
with the run's length.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from teleop.simulation.run_log import RunLog
from teleop.viz.plot_data import Line, PlotData

AXES = ("x", "y", "z", "rx", "ry", "rz")


def _lines(ax, lines: list[Line], label, unit_scale=1.0, style="-", labels=None):
    for k, (t, y) in enumerate(lines):
        name = labels[k] if labels else str(k + 1)
        ax.plot(t, unit_scale * y, style, label=f"{label}{name}")


def _data(log: RunLog | PlotData) -> PlotData:
    """What the figures draw of a log (read once: :func:`write_figures` passes it on)."""
    return log if isinstance(log, PlotData) else PlotData(log)


def _finish(fig, ax_list, path: Path) -> Path:
    for ax in ax_list:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def _subplots(rows: int, cols: int, figsize, **options):
    """A figure and its axes, without pyplot."""
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(rows, cols, **options)


def end_effector_positions(log: RunLog | PlotData, out: Path) -> Path:
    """Fig. 4: both end-effectors' task coordinates over time, each in its own frame."""
    data = _data(log)
    fig, axes = _subplots(2, 1, (8, 6), sharex=True)
    for ax, arm in zip(axes, ("x1", "x2"), strict=True):
        _lines(ax, data.lines(arm)[:3], f"{arm} ", labels=AXES)
        ax.set_ylabel(f"{'master' if arm == 'x1' else 'slave'} position [m]")
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title("End-effector positions (Fig. 4)")
    return _finish(fig, axes, out / "end_effector_positions.png")


def paths(log: RunLog | PlotData, out: Path) -> Path:
    """Fig. 5: the paths of both end-effectors in their first two position axes."""
    data = _data(log)
    fig, axes = _subplots(1, 2, (9, 4.5))
    for ax, arm, color in zip(axes, ("x1", "x2"), ("tab:blue", "tab:orange"), strict=True):
        block = data.path(arm)
        if block.shape[1] >= 2:
            ax.plot(block[:, 0], block[:, 1], color=color, label=arm)
            ax.set_xlabel("first task axis [m]")
            ax.set_ylabel("second task axis [m]")
            ax.axis("equal")
        else:
            ax.plot(*data.lines(arm)[0], color=color, label=arm)
            ax.set_xlabel("time [s]")
            ax.set_ylabel("position [m]")
        ax.set_title(("master" if arm == "x1" else "slave") + " path (Fig. 5)")
    return _finish(fig, axes, out / "end_effector_paths.png")


def coordination_error(log: RunLog | PlotData, out: Path) -> Path:
    """Fig. 6: the shape system, x1 - x2 in mapped coordinates, over time [mm]."""
    data = _data(log)
    fig, ax = _subplots(1, 1, (8, 4))
    _lines(ax, data.lines("xE")[: data.position_dim], "xE ", 1e3, labels=AXES)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("coordination error [mm]")
    ax.set_title("Shape system: coordination error (Fig. 6)")
    ax.set_yscale("symlog", linthresh=1.0)
    return _finish(fig, [ax], out / "coordination_error.png")


def joint_torques(log: RunLog | PlotData, out: Path) -> Path:
    """Fig. 7: the joint torques applied to both arms."""
    data = _data(log)
    fig, axes = _subplots(2, 1, (8, 6), sharex=True)
    _lines(axes[0], data.lines("tau1"), "tau1,")
    _lines(axes[1], data.lines("tau2"), "tau2,")
    axes[0].set_ylabel("master torque [N m]")
    axes[1].set_ylabel("slave torque [N m]")
    axes[1].set_xlabel("time [s]")
    axes[0].set_title("Joint control torques (Fig. 7)")
    return _finish(fig, axes, out / "joint_torques.png")


def human_and_environment(log: RunLog | PlotData, out: Path) -> Path:
    """Fig. 8: the human torque, true and as the controller used it, and the wall's torque."""
    data = _data(log)
    fig, axes = _subplots(2, 1, (8, 6), sharex=True)
    _lines(axes[0], data.lines("tau_h"), "true tau_h,")
    _lines(axes[0], data.lines("tau_h_hat"), "estimate,", style="--")
    _lines(axes[1], data.lines("tau_e"), "tau_e,")
    axes[0].set_ylabel("human torque [N m]")
    axes[1].set_ylabel("environment torque [N m]")
    axes[1].set_xlabel("time [s]")
    axes[0].set_title("Human torque and environment torque (Fig. 8)")
    return _finish(fig, axes, out / "human_and_environment_torques.png")


def slave_joints(log: RunLog | PlotData, out: Path) -> Path:
    """Fig. 9: the slave's joint positions (the secondary task shows here)."""
    data = _data(log)
    fig, ax = _subplots(1, 1, (8, 4))
    _lines(ax, data.lines("q2"), "q2,")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("slave joint position [rad]")
    ax.set_title("Slave joint positions (Fig. 9)")
    return _finish(fig, [ax], out / "slave_joint_positions.png")


def energy(log: RunLog | PlotData, out: Path) -> Path:
    """Energy and passivity: E, the cumulative works and the balance residual [J]."""
    data = _data(log)
    fig, axes = _subplots(2, 1, (8, 6), sharex=True)
    axes[0].plot(*data.lines("E_kin")[0], label="kinetic energy")
    if data.potential_varies:
        axes[0].plot(*data.lines("E_pot_change")[0], label="potential - E_pot(0)")
    for name in ("W_ctrl", "W_human", "W_env"):
        axes[0].plot(*data.lines(name)[0], label=f"{name} (cumulative work)")
    axes[0].set_ylabel("energy [J]")
    axes[0].set_title("Energy and passivity: eq. (15) asks W_ctrl <= c^2 (a bound, not its max)")
    axes[1].plot(*data.lines("residual")[0], color="k", label="E - E(0) - sum W")
    axes[1].set_ylabel("balance residual [J]")
    axes[1].set_xlabel("time [s]")
    return _finish(fig, axes, out / "energy_and_passivity.png")


def has_group(log: RunLog, name: str) -> bool:
    """Whether the log's layout holds the group ``name``."""
    return any(g.name == name for g in log.layout.groups)


def link_energy(log: RunLog | PlotData, out: Path) -> Path:
    """The link's books: W_link (>= 0 while the link is passive), E_pc and tank levels [J].

    W_link is the net energy both sites have put into the link so far, E_pc what the
    passivity layer dissipated, H_master and H_slave the tank levels (drawn when a run has
    tanks, i.e. the columns are not all nan).
    """
    data = _data(log)
    fig, axes = _subplots(2, 1, (8, 6), sharex=True)
    axes[0].plot(*data.lines("W_link")[0], label="W_link (net energy into the link)")
    axes[0].axhline(0.0, color="k", lw=0.8)
    axes[0].set_ylabel("link energy [J]")
    axes[0].set_title("Link energy: passive while W_link >= 0")
    axes[1].plot(*data.lines("E_pc")[0], color="tab:red", label="E_pc (dissipated)")
    for name in ("H_master", "H_slave"):
        t, level = data.lines(name)[0] if data.has(name) else (None, None)
        if level is not None and np.any(np.isfinite(level)):
            axes[1].plot(t, level, label=f"{name} (tank level)")
    axes[1].set_ylabel("passivity layer [J]")
    axes[1].set_xlabel("time [s]")
    return _finish(fig, axes, out / "link_energy.png")


def hand_and_wall_forces(log: RunLog | PlotData, out: Path) -> Path:
    """The task force the master received, f1_k, per axis, against the wall force f_e [N].

    f1_k is the task force the master applied from what the link delivered, i.e. what the
    hand feels (its first k entries: the position axes); f_e the force the wall applies to
    the slave, in the same task axes.
    """
    data = _data(log)
    k = data.position_dim
    fig, ax = _subplots(1, 1, (8, 4))
    _lines(ax, data.lines("f1_k")[:k], "f1_k ", labels=AXES)
    if data.has("f_e"):
        _lines(ax, data.lines("f_e")[:k], "f_e ", style="--", labels=AXES)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("force [N]")
    ax.set_title("Task force the master applied (f1_k) and wall force on the slave (f_e)")
    return _finish(fig, [ax], out / "hand_and_wall_forces.png")


FIGURES = (
    end_effector_positions,
    paths,
    coordination_error,
    joint_torques,
    human_and_environment,
    slave_joints,
    energy,
)
"""The figures of every run."""

LINK_FIGURES = (link_energy, hand_and_wall_forces)
"""The figures of a run with a link (drawn when the log has ``W_link`` and ``f1_k``)."""


def figures_for(log: RunLog) -> tuple:
    """The figures a log can draw: :data:`FIGURES`, and :data:`LINK_FIGURES` with a link."""
    linked = has_group(log, "W_link") and has_group(log, "f1_k")
    return FIGURES + LINK_FIGURES if linked else FIGURES


def write_figures(log: RunLog, out_dir: str | Path) -> list[Path]:
    """Write every figure of a run's log as PNG files into ``out_dir``; return their paths.

    The log is read once, chunk by chunk (:class:`~teleop.viz.plot_data.PlotData`).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    data = PlotData(log)
    return [figure(data, out) for figure in figures_for(log)]
