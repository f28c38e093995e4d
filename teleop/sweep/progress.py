"""The sweep's progress bar: points done, failed, diverged and remaining, with an ETA.

tqdm draws it when it is installed; otherwise one line on stderr is rewritten in place (on
a terminal) or printed every tenth of the sweep (in a log).
"""

from __future__ import annotations

import sys
import time


class SweepProgress:
    """Counts points as they finish and shows the counts.

    Args:
        total: Points to run in this sweep (skipped ones left out).
        label: Printed before the counts.
        enabled: Show anything at all.
    """

    def __init__(self, total: int, label: str = "sweep", enabled: bool = True):
        self.total, self.label, self.enabled = total, label, enabled
        self.done = self.failed = self.diverged = 0
        self.start = time.perf_counter()
        self._bar = _tqdm(total, label) if enabled else None
        self._shown = -1

    def update(self, failed: bool, diverged: bool = False) -> None:
        """Count one finished point (``failed``: it raised or its worker was lost)."""
        self.done += 1
        self.failed += int(failed)
        self.diverged += int(diverged)
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.set_postfix(failed=self.failed, diverged=self.diverged, refresh=False)
            self._bar.update(1)
            return
        tty = sys.stderr.isatty()
        tenth = (10 * self.done) // max(self.total, 1)
        if tty or tenth > self._shown or self.done == self.total:
            self._shown = tenth
            end = "" if tty and self.done < self.total else "\n"
            print(("\r" if tty else "") + self.line(), end=end, file=sys.stderr, flush=True)

    def line(self) -> str:
        """``sweep: 12/36 done, 1 failed, 2 diverged, 24 left, ETA 0:01:05``."""
        left = self.total - self.done
        elapsed = time.perf_counter() - self.start
        eta = elapsed / self.done * left if self.done else float("nan")
        return (
            f"{self.label}: {self.done}/{self.total} done, {self.failed} failed, "
            f"{self.diverged} diverged, {left} left, ETA {_clock(eta)}"
        )

    def close(self) -> None:
        """End the bar."""
        if self._bar is not None:
            self._bar.close()


def _clock(seconds: float) -> str:
    if seconds != seconds:  # NaN: nothing finished yet
        return "-"
    s = int(round(seconds))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


def _tqdm(total: int, label: str):
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, desc=label, unit="point", file=sys.stderr)
