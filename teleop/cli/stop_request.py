"""A stop request set by SIGINT, SIGTERM or SIGHUP: the simulator stops at the next tick.

SIGHUP is what a closed terminal or SSH session sends: it stops a run as SIGTERM does, the
log so far kept, unless the process was started with SIGHUP ignored (``nohup``), which it
then keeps ignoring.
"""

from __future__ import annotations

import signal

#: The signals that ask a command to stop (:func:`stop_signals`: those it handles).
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
_EARLY: list[int] = []  # a stop signal that came before any StopRequest (while starting up)


def interrupt_early(signum, frame) -> None:
    """The command line's handler until a :class:`StopRequest` takes over.

    Remembers the signal, and raises :class:`KeyboardInterrupt` unless that is not safe
    where the signal came (:func:`unsafe_to_raise`): then the next :class:`StopRequest`
    (or the command's next :func:`stop_if_requested`) raises it.
    """
    _EARLY.append(signum)
    if not unsafe_to_raise(frame):
        raise KeyboardInterrupt


_UNSAFE_MODULES = ("numba", "llvmlite")  # compilers whose objects break half-built


def unsafe_to_raise(frame) -> bool:
    """Whether ``frame`` runs inside an import or inside numba's or llvmlite's own code.

    An exception raised there is not safe: trimesh catches every exception while it is
    imported and later fails on what it kept (a TypeError traceback); one raised through
    Boost.Python's module code leaves CPython's unhandled-KeyboardInterrupt flag set, so
    the process dies by SIGINT (exit -2) after it returned 130; one raised into llvmlite
    leaves a half-built object whose finaliser prints a traceback; one raised into numba's
    import once crashed the interpreter (SIGSEGV).
    """
    while frame is not None:
        module = frame.f_globals.get("__name__") or ""
        if frame.f_code.co_filename.startswith("<frozen importlib") or (
            module.partition(".")[0] in _UNSAFE_MODULES
        ):
            return True
        frame = frame.f_back
    return False


def stop_signals() -> tuple[int, ...]:
    """The stop signals to handle: :data:`STOP_SIGNALS`, but SIGHUP where it is ignored.

    A process started by ``nohup`` (SIGHUP ignored) is meant to outlive its terminal.
    """
    return tuple(
        s for s in STOP_SIGNALS if s != signal.SIGHUP or signal.getsignal(s) != signal.SIG_IGN
    )


def stop_if_requested() -> None:
    """Raise :class:`KeyboardInterrupt` if a stop signal came while modules were imported."""
    if _EARLY:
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

    Inside the ``with`` block the first stop signal only records the request (the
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
        stop_if_requested()  # a stop asked for while starting up, not raised then: stop here
        for signum in stop_signals():
            self._previous[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, *exc) -> None:
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)

    def _handle(self, signum, frame) -> None:
        if self.signal is not None and not self._held and not unsafe_to_raise(frame):
            raise KeyboardInterrupt
        self.signal = self.signal or signum
