"""Peak memory of ``teleop run`` against the simulated duration: the log streams to disk.

Each run is ``teleop run CONFIG --duration D --no-plots`` in a fresh process, started by a
small driver process that reports ``resource.getrusage(RUSAGE_CHILDREN).ru_maxrss`` (the
peak resident set of its one child), so the figures are those of the real command. A
first short run fills numba's on-disk cache, so that neither measured run pays for
compiling the kernels (which alone can add 100 MB or more to a peak).
Flat memory means the ratio of the long run's peak to the short one's stays near 1 (the
log no longer grows in memory: about 0.5 MB per simulated second before it streamed).

Run: ``teleop bench --memory`` or ``python -m teleop.benchmark.memory_bench``.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from teleop.errors import TeleopError

_DRIVER = (
    "import resource, subprocess, sys\n"
    "done = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,"
    " text=True)\n"
    "print(done.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
    "sys.stderr.write(done.stderr[-400:])\n"
)


def peak_rss_mb(config: str, duration_s: float, out: Path) -> tuple[float, float]:
    """Peak RSS [MB] and wall-clock time [s] of one ``teleop run`` in a fresh process."""
    command = [sys.executable, "-m", "teleop", "run", config, "--duration", str(duration_s)]
    command += ["--no-plots", "--out", str(out), "--force"]
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", _DRIVER, *command], capture_output=True, text=True, check=False
    )
    wall = time.perf_counter() - start
    try:
        code, kilobytes = (int(x) for x in done.stdout.split())
    except ValueError:
        code, kilobytes = -1, 0
    if code not in (0, 3):  # 3: diverged, still a complete run
        raise TeleopError(
            f"teleop run {config} --duration {duration_s} failed (exit {code}): "
            f"{(done.stderr.strip().splitlines() or ['no output'])[-1]}"
        )
    return kilobytes / 1024.0, wall  # ru_maxrss is in kB on Linux


def memory_figures(config: str = "paper", durations_s: tuple[float, float] = (30.0, 300.0)) -> dict:
    """Peak RSS of a short and a long run of ``config`` without plots, and their ratio.

    Args:
        config: A shipped config name or a TOML file.
        durations_s: (short, long) simulated durations [s].

    Returns:
        ``{"config", "runs": [{"duration_s", "peak_rss_mb", "wall_clock_s"}, ...],
        "ratio"}`` with ratio = peak(long) / peak(short).
    """
    runs = []
    with tempfile.TemporaryDirectory(prefix="teleop-memory-") as folder:
        peak_rss_mb(config, 0.05, Path(folder) / "warm-up")  # fills numba's on-disk cache
        for k, duration in enumerate(durations_s):
            peak, wall = peak_rss_mb(config, duration, Path(folder) / f"run{k}")
            runs.append({"duration_s": duration, "peak_rss_mb": peak, "wall_clock_s": wall})
    return {
        "config": config,
        "runs": runs,
        "ratio": runs[-1]["peak_rss_mb"] / runs[0]["peak_rss_mb"],
    }


def memory_table(figures: dict) -> str:
    """A plain-text table of :func:`memory_figures`."""
    lines = [
        f"teleop run {figures['config']} --no-plots: peak memory against simulated time",
        "duration [s]  peak RSS [MB]  wall clock [s]",
    ]
    for run in figures["runs"]:
        lines.append(
            f"{run['duration_s']:12.0f}  {run['peak_rss_mb']:13.1f}  {run['wall_clock_s']:14.1f}"
        )
    lines.append(f"ratio long / short: {figures['ratio']:.3f}")
    return "\n".join(lines)


if __name__ == "__main__":
    result = memory_figures()
    print(json.dumps(result, indent=2) if "--json" in sys.argv else memory_table(result))
