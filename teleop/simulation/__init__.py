"""The closed loop: two plants and a controller, the streamed log and its layout, the summary."""

from teleop.simulation.log_layout import LogLayout, log_layout
from teleop.simulation.run_log import RunLog
from teleop.simulation.run_result import Divergence, RunResult
from teleop.simulation.scenario import Scenario
from teleop.simulation.simulator import Simulator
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
