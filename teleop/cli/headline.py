"""The few lines ``teleop run`` and ``teleop summary`` print about a run.

A line that reports an event (torques saturated, a task inverse damped near a singularity, a
joint beyond its limits) appears only when the event happened; the orientation error only for
a task with rotation. The max, after-settling and final values of an error share one format
(:func:`figure_format`).
"""

from __future__ import annotations

import math
from pathlib import Path


def headline(summary: dict, out: Path) -> str:
    """The figures a reader checks first, from a run's summary."""
    state = " (interrupted)" if summary.get("interrupted") else ""
    if summary.get("diverged"):
        state = f" (diverged at {summary['diverged']['time_s']:.3f} s)"
    written = sorted(p.name + "/" * p.is_dir() for p in Path(out).iterdir()) if out else []
    rotation = summary.get("orientation_error_rad")
    return "\n".join(
        [
            f"mode {summary['mode']}, {summary['duration_s']:.3g} s simulated{state} in "
            f"{summary['wall_clock_s']:.1f} s (x{summary['real_time_factor'] or 0:.2f} real time)",
            _error_line("coordination error", summary["coordination_error_m"], 1e3, "mm"),
            *([_error_line("orientation error", rotation, 1.0, "rad")] if rotation else []),
            *_event_lines(summary["events"]),
            f"max |tau1| {summary['max_abs_tau1_Nm']:.3f} N m, max |tau2| "
            f"{summary['max_abs_tau2_Nm']:.3f} N m; observer rms error "
            f"{summary['observer_rms_error_Nm']:.2e} N m",
            _wall_line(summary),
            _energy_line(summary["energy"]),
            *(_link_lines(summary) if summary.get("link") else []),
            f"in {out}/ ({', '.join(written)})",
        ]
    )


def figure_format(values: list[float]) -> str:
    """One format spec for figures printed side by side (in the unit printed).

    Fixed point with the decimals that give the smallest non-zero figure three significant
    digits, at least 3 (106.539, 0.227; 0.0214, 0.0210); scientific for all when that
    figure is below 1e-3 (5.00e-02, 2.50e-05), so that no figure shows as zero.
    """
    if not all(math.isfinite(v) for v in values):
        return ".2e"
    nonzero = [abs(v) for v in values if v != 0]
    smallest = min(nonzero, default=1.0)
    if smallest < 1e-3:
        return ".2e"
    return f".{max(3, 2 - math.floor(math.log10(smallest)))}f"


def _error_line(name: str, error: dict, scale: float, unit: str) -> str:
    """``name: max X unit, after settling Y unit, final Z unit``, X, Y, Z in one format.

    Args:
        name: What the error is.
        error: Its ``max``, ``settled`` (None: the run ended before settling) and ``final``.
        scale: From the summary's unit to the printed one (1e3: [m] to [mm]).
        unit: The printed unit.
    """
    present = [scale * error[key] for key in ("max", "settled", "final") if error[key] is not None]
    spec = figure_format(present)

    def shown(value: float | None) -> str:
        return "-" if value is None else format(scale * value, spec)

    return (
        f"{name}: max {shown(error['max'])} {unit}, after settling {shown(error['settled'])} "
        f"{unit}, final {shown(error['final'])} {unit}"
    )


def _event_lines(events: dict) -> list[str]:
    """``N of M ticks`` for the saturated and the damped (singular) ticks; a joint-limit excess.

    Each line only when its event happened. ``events["ticks"]`` (the logged control ticks) is
    missing from the summaries of runs written before it was added: then only N is printed.
    """
    total = events.get("ticks")
    of = "" if total is None else f" of {total}"
    lines = []
    if events["saturated_ticks"]:
        lines.append(f"saturated: {events['saturated_ticks']}{of} ticks (a torque at its limit)")
    if events["damped_ticks"]:
        lines.append(
            f"damped (singular): {events['damped_ticks']}{of} ticks (damped least squares)"
        )
    if events.get("joint_limit_excess_rad"):
        lines.append(f"joint limits exceeded by up to {events['joint_limit_excess_rad']:.3g} rad")
    return lines


def _wall_line(summary: dict) -> str:
    """How long the slave touched a wall in total [s] and the largest wall force [N]."""
    if not summary["wall_contact_s"]:
        return "wall: no contact"
    return (
        f"wall: in contact for {summary['wall_contact_s']:.2f} s in total, max force "
        f"{summary['max_wall_force_N']:.3f} N"
    )


def _energy_line(energy: dict) -> str:
    """The energy balance's residual relative to the total work, and max W_ctrl [J]."""
    return (
        f"energy balance residual {energy['balance_residual_rel']:.2e} of the total work; "
        f"max W_ctrl {energy['W_ctrl_max_J']:.3e} J"
    )


def _link_lines(summary: dict) -> list[str]:
    """The delayed link's lines (docs/delay.md): passivity, packets; its energy books [J]."""
    link, p = summary["link"], summary["link"]["packets"]
    tanks = "" if link["H_J"] is None else f", tanks min {link['H_J']['min']:.3g} J"
    delayed = summary["delayed_coordination_error_m"]["max"]
    return [
        f"link {link['passivity']}, delay {link['delay_ms']} ms: {p['sent']} packets, "
        f"{p['lost']} lost, {p['late_dropped']} late; delayed error max {1e3 * delayed:.2f} mm",
        f"link energy: W_link min {link['W_link_J']['min']:.3g} J, E_pc {link['E_pc_J']:.3g} J"
        f"{tanks}",
    ]
