"""The few lines ``teleop run`` and ``teleop summary`` print about a run."""

from __future__ import annotations

from pathlib import Path


def headline(summary: dict, out: Path) -> str:
    """The figures a reader checks first, from a run's summary."""
    e = summary["coordination_error_m"]
    settled = "-" if e["settled"] is None else f"{1e3 * e['settled']:.3f}"
    en = summary["energy"]
    state = " (interrupted)" if summary.get("interrupted") else ""
    written = sorted(p.name + "/" * p.is_dir() for p in Path(out).iterdir()) if out else []
    return "\n".join(
        [
            f"mode {summary['mode']}, {summary['duration_s']:.3g} s simulated{state} in "
            f"{summary['wall_clock_s']:.1f} s (x{summary['real_time_factor'] or 0:.2f} real time)",
            f"coordination error: max {1e3 * e['max']:.2f} mm, after settling {settled} mm, "
            f"final {1e3 * e['final']:.3f} mm",
            f"max |tau1| {summary['max_abs_tau1_Nm']:.3f} N m, max |tau2| "
            f"{summary['max_abs_tau2_Nm']:.3f} N m",
            f"wall contact {summary['wall_contact_s']:.2f} s, max force "
            f"{summary['max_wall_force_N']:.3f} N; observer rms error "
            f"{summary['observer_rms_error_Nm']:.2e} N m",
            f"energy balance residual {en['balance_residual_rel']:.2e} of the total work; "
            f"max W_ctrl {en['W_ctrl_max_J']:.3e} J",
            *([_link_line(summary)] if summary.get("link") else []),
            f"in {out}/ ({', '.join(written)})",
        ]
    )


def _link_line(summary: dict) -> str:
    """The delayed link's line (docs/delay.md): passivity, packets, energy books."""
    link, p = summary["link"], summary["link"]["packets"]
    tanks = "" if link["H_J"] is None else f", tanks min {link['H_J']['min']:.3g} J"
    delayed = summary["delayed_coordination_error_m"]["max"]
    return (
        f"link {link['passivity']}, delay {link['delay_ms']} ms: {p['sent']} packets, "
        f"{p['lost']} lost, {p['late_dropped']} late; W_link min {link['W_link_J']['min']:.3g} J, "
        f"E_pc {link['E_pc_J']:.3g} J{tanks}; delayed error max {1e3 * delayed:.2f} mm"
    )
