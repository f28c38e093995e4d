"""Simulation of the closed loop: integrator, log, summary, scenarios from configs."""

from teleop.simulation.run_log import RunLog, log_columns
from teleop.simulation.scenario import Scenario
from teleop.simulation.simulator import Divergence, RunResult, Simulator
from teleop.simulation.summary import summarize

__all__ = ["Divergence", "RunLog", "RunResult", "Scenario", "Simulator", "log_columns", "summarize"]
