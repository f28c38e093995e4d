"""Site processes for the network tests: loopback only, each stopped by its PID."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from teleop.simulation.run_log import RunLog

#: The sites' scheduling: the real-time policy when the tests run as root, as a lab runs a
#: real-time loop on a shared computer (the machine running the tests is shared with other
#: jobs: at the normal policy a site may lose the processor for more than the watchdog time).
PRIORITY = ["--realtime", "10"] if os.geteuid() == 0 else []
STARTUP_S = 90.0  # bound on a site's start (imports, model loading, warm-up) on a busy machine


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
    """A slave site and a master site on loopback; both killed by PID on the way out."""
    port = free_port()
    common = ["--duration", str(duration), *PRIORITY, *extra]
    slave = SiteProcess(["slave", config, "--listen", str(port), "--out", str(tmp / "slave"),
                         *common, *slave_extra], tmp)  # fmt: skip
    master = None
    try:
        slave.wait_for("waiting for the peer")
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
