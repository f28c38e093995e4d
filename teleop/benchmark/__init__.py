"""Benchmarks of the control step and the simulator (``teleop bench``)."""

from teleop.benchmark.control_step_bench import bench_pair, run_benchmark

__all__ = ["bench_pair", "run_benchmark"]
