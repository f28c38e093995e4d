"""A stop request set by SIGINT or SIGTERM: the simulator stops at the next tick."""

from __future__ import annotations

import signal

_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopRequest:
    """Call it to ask whether a stop was requested; use it as a context manager.

    Inside the ``with`` block the first SIGINT or SIGTERM only records the request (the
    run stops at its next tick and what it computed is written); a second one raises
    :class:`KeyboardInterrupt` at once, until :meth:`hold`: from then on (the outputs are
    being written) every signal is only recorded. The previous handlers are restored on
    exit.

    Attributes:
        signal: The first signal received (None: none yet).
    """

    def __init__(self):
        self.signal: int | None = None
        self._previous: dict[int, object] = {}
        self._held = False

    def hold(self) -> None:
        """From now on a signal only records a stop: what was computed is being written."""
        self._held = True

    def __call__(self) -> bool:
        """Whether a stop was requested."""
        return self.signal is not None

    def __enter__(self) -> StopRequest:
        for signum in _SIGNALS:
            self._previous[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, *exc) -> None:
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)

    def _handle(self, signum, frame) -> None:
        if self.signal is not None and not self._held:
            raise KeyboardInterrupt
        self.signal = self.signal or signum
