"""A stop request set by SIGINT or SIGTERM: the simulator stops at the next tick."""

from __future__ import annotations

import signal

_SIGNALS = (signal.SIGINT, signal.SIGTERM)
_EARLY: list[int] = []  # a stop signal that came before any StopRequest (while starting up)


def interrupt_early(signum, frame) -> None:
    """The command line's handler until a :class:`StopRequest` takes over.

    Raises :class:`KeyboardInterrupt`, and remembers the signal: a library that catches
    every exception while it is imported (trimesh does) cannot make it lost, since the next
    :class:`StopRequest` raises it again.
    """
    _EARLY.append(signum)
    raise KeyboardInterrupt


def note_early(signum, frame) -> None:
    """The command line's handler while it imports its modules: only remember the signal.

    An exception raised into the import of a compiled library (numba, Pinocchio) can leave
    the interpreter broken (seen: a segmentation fault); the command stops once they are in.
    """
    _EARLY.append(signum)


def interrupted_early() -> bool:
    """Whether a stop signal has come since :func:`forget_early_interrupts`."""
    return bool(_EARLY)


def forget_early_interrupts() -> None:
    """A new command: no stop signal seen yet."""
    _EARLY.clear()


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
        if _EARLY:  # a stop asked for while starting up, swallowed on the way: stop here
            raise KeyboardInterrupt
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
