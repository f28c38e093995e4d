"""Simulation of the closed loop: integrator, log, summary, scenarios from configs."""

from teleop.simulation.log_layout import LogLayout, log_layout
from teleop.simulation.run_log import RunLog
from teleop.simulation.scenario import Scenario
from teleop.simulation.simulator import Divergence, RunResult, Simulator
from teleop.simulation.summary import summarize

__all__ = [
    "Divergence",
    "LogLayout",
    "RunLog",
    "RunResult",
    "Scenario",
    "Simulator",
    "log_layout",
    "summarize",
]
