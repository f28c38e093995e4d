"""The run's summary: the figures a reader checks first, computed from the log chunk by chunk.

The log is read in chunks (:meth:`RunLog.chunks`), so the summary of a run of any length
needs the memory of one chunk. Every figure is a running reduction (max, sum, count, last).
"""

from __future__ import annotations

import numpy as np

from teleop.control.energy_terms import COLUMNS
from teleop.simulation.reduction import Reduction
from teleop.simulation.run_log import LogView, RunLog
from teleop.simulation.simulator import RunResult

WORKS = ("W_ctrl", "W_human", "W_env")
#: The controller's works by term (:mod:`teleop.control.energy_terms`), when logged.
TERM_WORKS = COLUMNS


def _limit_excess(angles: np.ndarray, limits) -> float:
    """Largest excursion [rad] of logged joint coordinates beyond their limits (0: none)."""
    if limits is None:
        return 0.0
    excess = np.maximum(angles - limits.angle_upper, limits.angle_lower - angles)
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
    layout = result.log.layout
    books = _SummaryBooks(layout.position_dim, settling_time_s, secondary_cost, limits)
    for chunk in result.log.chunks():
        books.add(chunk)
    duration = books.all.last["t"]
    return {
        "mode": mode,
        "n1": layout.size("q1"),
        "n2": layout.size("q2"),
        "duration_s": duration,
        "control_rate_hz": control_rate_hz,
        "physics_rate_hz": physics_rate_hz,
        "integrator": integrator,
        "settling_time_s": settling_time_s,
        **books.error_figures(rotation=layout.size("xE") > layout.position_dim),
        **books.effort_figures(1.0 / control_rate_hz),
        "energy": books.energy.figures(),
        **_outcome(result, duration),
    }


class _SummaryBooks:
    """The summary's running reductions over the chunks of a log (all rows, settled rows)."""

    def __init__(self, k: int, settling_time_s: float, secondary_cost, limits):
        """Empty books.

        Args:
            k: The task's position dimension (the first k entries of xE are positions [m]).
            settling_time_s: Start of the ``settled`` window [s].
            secondary_cost: q2 -> g(q2), the secondary task's cost, if any.
            limits: (master, slave) :class:`JointLimits`, or None.
        """
        self.all, self.settled = Reduction(), Reduction()
        self.rows, self.limit_excess_rad, self.energy = 0, 0.0, _EnergyBooks()
        self._k, self._settling_time_s = k, settling_time_s
        self._secondary_cost, self._limits = secondary_cost, limits

    def add(self, chunk: LogView) -> None:
        """Fold in one chunk: its series, its joint-limit excursions [rad], its energy."""
        self.rows += chunk.rows
        settled = chunk.column("t") >= self._settling_time_s
        for name, values in _series(chunk, self._k, self._secondary_cost).items():
            self.all.add(name, values)
            self.settled.add(name, values, settled)
        for arm, group in ((0, "q1"), (1, "q2")):
            arm_limits = None if self._limits is None else self._limits[arm]
            excess = _limit_excess(chunk.block(group), arm_limits)
            self.limit_excess_rad = max(self.limit_excess_rad, excess)
        self.energy.add(chunk)

    def _rms(self, name: str) -> float:
        """Root mean square over all rows of a series of squares (``err2`` [m^2]: [m])."""
        return float(np.sqrt(self.all.sum[name] / self.rows))

    def error_figures(self, rotation: bool) -> dict:
        """The coordination error [m] and, for a task with rotation, the orientation error [rad]."""
        r, settled = self.all, self.settled.max
        return {
            "coordination_error_m": {
                "max": r.max["err"],
                "rms": self._rms("err2"),
                "final": r.last["err"],
                "settled": settled.get("err"),
            },
            "orientation_error_rad": {
                "max": r.max["rot"],
                "final": r.last["rot"],
                "settled": settled.get("rot"),
            }
            if rotation
            else None,
        }

    def effort_figures(self, dt: float) -> dict:
        """Events (ticks, clutch time [s]), torques [N m], secondary cost, observer, wall [N].

        ``events.ticks`` counts the logged control ticks (rows of the log, t = 0 included), the
        whole of which ``saturated_ticks`` (a torque clipped to its limit) and ``damped_ticks``
        (a task inverse damped near a singularity) are parts. ``wall_contact_s`` is the total
        time [s] the slave touches a wall (not a time of day).

        Args:
            dt: The control period [s] (a tick's share of the clutch and contact times).
        """
        r = self.all
        return {
            "events": {
                "ticks": self.rows,
                "saturated_ticks": int(r.sum["saturated"]),
                "damped_ticks": int(r.sum["damped"]),
                "clutch_s": r.sum["clutch"] * dt,
                "joint_limit_excess_rad": self.limit_excess_rad,
            },
            "max_abs_tau1_Nm": r.max["tau1"],
            "max_abs_tau2_Nm": r.max["tau2"],
            "secondary_task": {
                "final": r.last["cost"],
                "max_settled": self.settled.max.get("cost"),
            },
            "observer_rms_error_Nm": self._rms("observer2"),
            "wall_contact_s": r.sum["contact"] * dt,
            "max_wall_force_N": r.max["f_e"],
        }


def _outcome(result: RunResult, duration_s: float) -> dict:
    """How the run ended: divergence, interruption, wall-clock time [s], real-time factor [-]."""
    return {
        "diverged": None
        if result.diverged is None
        else {"time_s": result.diverged.time_s, "cause": result.diverged.cause},
        "interrupted": result.interrupted,
        "wall_clock_s": result.wall_clock_s,
        "real_time_factor": duration_s / result.wall_clock_s if result.wall_clock_s > 0 else None,
    }


def _series(chunk: LogView, k: int, secondary_cost) -> dict[str, np.ndarray]:
    """The per-row series the summary reduces, for one chunk."""
    xE = chunk.block("xE")
    err = np.linalg.norm(xE[:, :k], axis=1)
    f_e = np.linalg.norm(chunk.block("f_e"), axis=1)
    q2 = chunk.block("q2")
    observer = chunk.block("tau_h") - chunk.block("tau_h_hat")
    cost = np.array([secondary_cost(q) for q in q2]) if secondary_cost else np.zeros(chunk.rows)
    series = {
        "t": chunk.column("t"),
        "err": err,
        "err2": err**2,
        "saturated": chunk.column("saturated"),
        "damped": chunk.column("damped"),
        "clutch": chunk.column("clutch"),
        "tau1": np.abs(chunk.block("tau1")).max(axis=1),
        "tau2": np.abs(chunk.block("tau2")).max(axis=1),
        "cost": cost,
        "observer2": np.sum(observer**2, 1),
        "contact": (f_e > 0).astype(float),
        "f_e": f_e,
    }
    if xE.shape[1] > k:
        series["rot"] = np.linalg.norm(xE[:, k:], axis=1)
    return series


class _EnergyBooks:
    """Running energy balance over the chunks (see :func:`energy_figures`)."""

    def __init__(self):
        self.first: float | None = None
        self.previous: np.ndarray | None = None  # last row's works, for the differences
        self.total = 0.0
        self.residual = 0.0
        self.works = Reduction()

    def add(self, chunk: LogView) -> None:
        """Fold in one chunk."""
        energy = chunk.column("E_kin") + chunk.column("E_pot")
        works = np.stack([chunk.column(c) for c in WORKS], axis=1)
        if self.first is None:
            self.first, self.previous = float(energy[0]), works[0]
        residual = energy - self.first - works.sum(axis=1)
        finite = ~np.isnan(residual)  # (NaN rows count in no figure, as in Reduction)
        self.residual = max(self.residual, float(np.abs(residual).max(initial=0.0, where=finite)))
        steps = np.abs(np.diff(np.vstack([self.previous, works]), axis=0))
        self.total += float(np.nansum(steps))
        self.previous = works[-1]
        for j, name in enumerate(WORKS):
            self.works.add(name, works[:, j])
        self.works.add("E_kin", chunk.column("E_kin"))
        self._add_terms(chunk)

    def _add_terms(self, chunk: LogView) -> None:
        """The works by term and the null-space tank, if the log has them (docs/energy.md)."""
        names = set(chunk.layout.columns)
        for name in TERM_WORKS:
            if name in names:
                self.works.add(name, chunk.column(name))
        if "W_gravity_comp" in names:  # its work is the change of E_pot, which E carries
            net = chunk.column("W_ctrl") - chunk.column("W_gravity_comp")
            self.works.add("W_ctrl_less_gravity", net)
        if "H_null" in names:
            self.works.add("H_null", -chunk.column("H_null"))  # max of -H: the minimum
            self.works.add("null_scale", -chunk.column("null_scale"))

    def figures(self) -> dict:
        """The energy figures."""
        w = self.works
        return {
            "balance_residual_J": self.residual,
            "balance_residual_rel": self.residual / self.total if self.total > 0 else 0.0,
            "total_abs_work_J": self.total,
            "W_ctrl_max_J": w.max["W_ctrl"],
            "W_ctrl_final_J": w.last["W_ctrl"],
            "W_human_J": w.last["W_human"],
            "W_env_J": w.last["W_env"],
            "E_kin_max_J": w.max["E_kin"],
        } | self._term_figures()

    def _term_figures(self) -> dict:
        """``by_term``: each term's final work [J], their sum and its gap to W_ctrl; the tank."""
        w = self.works
        if TERM_WORKS[0] not in w.last:
            return {}
        by_term = {name[2:] + "_J": w.last[name] for name in TERM_WORKS}
        total = sum(by_term.values())
        figures = {
            "by_term": by_term,
            "by_term_sum_J": total,
            "by_term_gap_J": w.last["W_ctrl"] - total,
            "W_ctrl_less_gravity_max_J": w.max["W_ctrl_less_gravity"],
        }
        if "H_null" in w.last:
            figures["null_tank"] = {
                "final_J": -w.last["H_null"],
                "min_J": -w.max["H_null"],
                "min_scale": -w.max["null_scale"],
            }
        return figures


def energy_figures(log: RunLog) -> dict:
    """Energy balance and passivity figures.

    ``balance_residual_rel`` is max_t |E(t) - E(0) - W_ctrl - W_human - W_env| over the
    total absolute work sum_k |dW_k|; ``W_ctrl_max_J`` is max_t W_ctrl(t) [J], measured
    (eq. 15 of Assumption 4 asks W_ctrl <= c^2, a bound).
    """
    books = _EnergyBooks()
    for chunk in log.chunks():
        books.add(chunk)
    return books.figures()
