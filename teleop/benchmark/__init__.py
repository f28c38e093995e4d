"""Benchmarks of the control step and the simulator (``teleop bench``)."""

from teleop.benchmark.control_step_bench import bench_pair, run_benchmark
from teleop.benchmark.step_profile import profile_step

__all__ = ["bench_pair", "profile_step", "run_benchmark"]
