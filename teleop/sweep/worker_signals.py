"""The worker plugin of a sweep's LocalCluster: its worker processes ignore SIGINT.

A Ctrl-C reaches every process of the terminal's process group. Only the sweep's own process
reacts (it cancels what is left and keeps every finished point, see
:func:`teleop.sweep.runner.run_sweep`); without this plugin each worker process would also stop
with its own KeyboardInterrupt traceback. The plugin is a worker argument, so a worker that its
nanny restarts ignores SIGINT too.
"""

from __future__ import annotations

import signal
import threading

from distributed import WorkerPlugin


class IgnoreSigint(WorkerPlugin):
    """Set SIGINT to ``SIG_IGN`` in the worker's process.

    Only where the worker runs on the process's main thread (a worker process of a
    LocalCluster); a worker on a thread of another process leaves that process alone.
    """

    name = "teleop-ignore-sigint"

    def setup(self, worker) -> None:
        """Ignore SIGINT from now on in this process."""
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
