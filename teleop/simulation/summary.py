"""The run's summary: the figures a reader checks first, computed from the log."""

from __future__ import annotations

import numpy as np

from teleop.simulation.run_log import RunLog
from teleop.simulation.simulator import RunResult


def _limit_excess(angles: np.ndarray, limits) -> float:
    """Largest excursion [rad] of logged joint coordinates beyond the limits (0: none)."""
    if limits is None or limits.lower.shape[0] != angles.shape[1]:
        return 0.0
    excess = np.maximum(angles - limits.upper, limits.lower - angles)
    return float(max(excess.max(), 0.0))


def summarize(
    result: RunResult,
    *,
    mode: str,
    control_rate_hz: float,
    physics_rate_hz: float,
    settling_time_s: float,
    secondary_cost=None,
    limits=None,
    integrator: str = "rk4",
) -> dict:
    """Summary figures of a run (SI units, names carry the unit).

    Args:
        result: The run.
        mode: The decomposition's mode.
        control_rate_hz: The control rate used [Hz].
        physics_rate_hz: The physics rate used [Hz].
        settling_time_s: Start of the ``settled`` window [s].
        secondary_cost: q2 -> g(q2), the secondary task's cost, if any.
        limits: (master, slave) :class:`JointLimits`, to report limit excursions.
        integrator: The simulator's integrator.
    """
    log = result.log
    t = log.column("t")
    q2 = log.block("q2")
    xE = log.block("xE")
    k = log.block("f_e").shape[1]  # position coordinates
    err = np.linalg.norm(xE[:, :k], axis=1)
    rot = np.linalg.norm(xE[:, k:], axis=1) if xE.shape[1] > k else None
    settled = t >= settling_time_s
    dt = 1.0 / control_rate_hz
    f_e = np.linalg.norm(log.block("f_e"), axis=1)
    tau_h, tau_h_hat = log.block("tau_h"), log.block("tau_h_hat")
    cost = np.array([secondary_cost(q) for q in q2]) if secondary_cost else np.zeros(len(t))
    duration = float(t[-1]) if len(t) else 0.0

    def settled_max(values: np.ndarray) -> float | None:
        return float(values[settled].max()) if np.any(settled) else None

    return {
        "mode": mode,
        "n1": log.block("q1").shape[1],
        "n2": q2.shape[1],
        "duration_s": duration,
        "control_rate_hz": control_rate_hz,
        "physics_rate_hz": physics_rate_hz,
        "integrator": integrator,
        "settling_time_s": settling_time_s,
        "coordination_error_m": {
            "max": float(err.max()),
            "rms": float(np.sqrt(np.mean(err**2))),
            "final": float(err[-1]),
            "settled": settled_max(err),
        },
        "orientation_error_rad": None
        if rot is None
        else {
            "max": float(rot.max()),
            "final": float(rot[-1]),
            "settled": settled_max(rot),
        },
        "events": {
            "saturated_ticks": int(log.column("saturated").sum()),
            "damped_ticks": int(log.column("damped").sum()),
            "clutch_s": float(log.column("clutch").sum() * dt),
            "joint_limit_excess_rad": max(
                _limit_excess(log.block("q1"), None if limits is None else limits[0]),
                _limit_excess(q2, None if limits is None else limits[1]),
            ),
        },
        "max_abs_tau1_Nm": float(np.abs(log.block("tau1")).max()),
        "max_abs_tau2_Nm": float(np.abs(log.block("tau2")).max()),
        "secondary_task": {"final": float(cost[-1]), "max_settled": settled_max(cost)},
        "observer_rms_error_Nm": float(np.sqrt(np.mean(np.sum((tau_h - tau_h_hat) ** 2, 1)))),
        "wall_contact_s": float(np.count_nonzero(f_e > 0) * dt),
        "max_wall_force_N": float(f_e.max()),
        "energy": energy_figures(log),
        "diverged": None
        if result.diverged is None
        else {"time_s": result.diverged.time_s, "cause": result.diverged.cause},
        "wall_clock_s": result.wall_clock_s,
        "real_time_factor": duration / result.wall_clock_s if result.wall_clock_s > 0 else None,
    }


def energy_figures(log: RunLog) -> dict:
    """Energy balance and passivity figures.

    ``balance_residual_rel`` is max_t |E(t) - E(0) - W_ctrl - W_human - W_env| over the
    total absolute work sum_k |dW_k|; ``W_ctrl_max_J`` is max_t W_ctrl(t), the c^2 of
    Assumption 4 (eq. 15).
    """
    energy = log.column("E_kin") + log.column("E_pot")
    works = {c: log.column(c) for c in ("W_ctrl", "W_human", "W_env")}
    residual = energy - energy[0] - sum(works.values())
    total = sum(float(np.abs(np.diff(w)).sum()) for w in works.values())
    return {
        "balance_residual_J": float(np.abs(residual).max()),
        "balance_residual_rel": float(np.abs(residual).max() / total) if total > 0 else 0.0,
        "total_abs_work_J": total,
        "W_ctrl_max_J": float(works["W_ctrl"].max()),
        "W_ctrl_final_J": float(works["W_ctrl"][-1]),
        "W_human_J": float(works["W_human"][-1]),
        "W_env_J": float(works["W_env"][-1]),
        "E_kin_max_J": float(log.column("E_kin").max()),
    }
