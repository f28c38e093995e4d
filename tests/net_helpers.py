"""Site processes for the network tests: loopback only, each stopped by its PID."""

from __future__ import annotations

import json
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from teleop.net.watchdog import LOST
from teleop.simulation.run_log import RunLog


def _realtime_allowed() -> bool:
    """Whether a child process may take the real-time policy, as ``teleop site --realtime``.

    Root with CAP_SYS_NICE may, or a user with an RLIMIT_RTPRIO; tried in a child.
    """
    probe = "import os; os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(10))"
    try:
        done = subprocess.run([sys.executable, "-c", probe], capture_output=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return done.returncode == 0


#: The sites' scheduling: the real-time policy where a process may take it, as a lab runs a
#: real-time loop on a shared computer (the machine running the tests is shared with other
#: jobs: at the normal policy a site may lose the processor for more than the watchdog time).
#: Root without CAP_SYS_NICE (a default container) may not: there the sites run at the normal
#: policy rather than exit 2 on ``--realtime``.
PRIORITY = ["--realtime", "10"] if _realtime_allowed() else []
STARTUP_S = 90.0  # bound on a site's start (imports, model loading, warm-up) on a busy machine
#: A site waits for its peer as long as the peer may take to start (``--connect-timeout``;
#: the default 10 s is shorter than a start on a loaded machine at the normal policy).
CONNECT = ["--connect-timeout", str(STARTUP_S)]
#: A run that must end done keeps its peer through a stall of a loaded machine (the default 2 s
#: peer timeout ends it with exit 4; the tests of a lost peer give their own).
STEADY = ["--peer-timeout", "60"]


def free_port() -> int:
    """A UDP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class SiteProcess:
    """``teleop site ...`` in its own process, its output collected by a reader thread."""

    def __init__(self, args: list[str], cwd: Path):
        cmd = [sys.executable, "-m", "teleop", "site", *args, "--host", "127.0.0.1"]
        self.proc = subprocess.Popen(
            cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        self.pid = self.proc.pid
        self.lines: list[str] = []
        self.stderr = ""
        self._out = threading.Thread(target=self._read, daemon=True)
        self._out.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.append(line)

    def wait_for(self, text: str, timeout_s: float = STARTUP_S) -> None:
        """Wait until a stdout line contains ``text`` (bounded; fails if the process ends)."""
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if any(text in line for line in self.lines):
                return
            if self.proc.poll() is not None:
                break
            time.sleep(0.02)
        raise AssertionError(f"no {text!r} from pid {self.pid}: {self.lines} {self.finish(1)}")

    def port(self, timeout_s: float = STARTUP_S) -> int:
        """The UDP port a site printed ("UDP port N, waiting for the peer"; bounded wait)."""
        self.wait_for("waiting for the peer", timeout_s)
        line = next(line for line in self.lines if "waiting for the peer" in line)
        match = re.search(r"UDP port (\d+)", line)
        assert match, f"no port in {line!r}"
        return int(match.group(1))

    def finish(self, timeout_s: float) -> int:
        """Wait for the exit status (bounded); stderr is kept in :attr:`stderr`."""
        try:
            self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.kill()
        self.stderr = self.proc.stderr.read()
        self._out.join(timeout=5)
        return self.proc.returncode

    def kill(self) -> None:
        """SIGKILL by PID if still running."""
        if self.proc.poll() is None:
            os.kill(self.pid, signal.SIGKILL)
            self.proc.wait(timeout=10)


@contextmanager
def site_pair(tmp: Path, config: str, duration: float, extra: list[str], master_extra=(),
              slave_extra=()):  # fmt: skip
    """A slave site and a master site on loopback; both killed by PID on the way out.

    The slave binds a free port itself (``--listen 0``) and prints it; the master is given it.
    """
    common = ["--duration", str(duration), *PRIORITY, *CONNECT, *extra]
    slave = SiteProcess(["slave", config, "--listen", "0", "--out", str(tmp / "slave"),
                         *common, *slave_extra], tmp)  # fmt: skip
    master = None
    try:
        port = slave.port()
        master = SiteProcess(["master", config, "--peer", f"127.0.0.1:{port}", "--out",
                              str(tmp / "master"), *common, *master_extra], tmp)  # fmt: skip
        yield master, slave, port
    finally:
        for p in (master, slave):
            if p is not None:
                p.kill()


def summary(folder: Path) -> dict:
    """A run folder's summary."""
    return json.loads((folder / "summary.json").read_text())


def site_log(folder: Path):
    """A site folder's log as a view."""
    return RunLog.read(folder).view()


def first_index(mask: np.ndarray) -> int:
    """Index of the first True (fails if none)."""
    hits = np.flatnonzero(mask)
    assert len(hits), "no such tick"
    return int(hits[0])


def fire_after(state: np.ndarray, i: int) -> int:
    """The first row at or after row i whose link state is lost (the watchdog's fire)."""
    return i + first_index(state[i:] == LOST)


def fires(state: np.ndarray) -> int:
    """How many times a log's link state turned lost (the watchdog's fires)."""
    lost = state == LOST
    return int(np.count_nonzero(lost[1:] & ~lost[:-1]) + lost[0])
