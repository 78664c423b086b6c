"""How the command line turns SIGTERM, SIGHUP and Ctrl-C into interrupts.

Inside :func:`handled_signals` (the CLI wraps every command in it) a signal
raises :class:`Terminated` (KeyboardInterrupt for Ctrl-C) in the main thread,
so that a run cleans up (pool workers ended, staging directory removed) and
exits with 128 + the signal number.  The interrupt is also recorded
(:func:`swath_fe.files.note_interrupt`), for three ways a library can lose it:

* raised inside a callback whose exceptions are dropped (h5py's weakref
  callbacks: "Exception ignored in ..."): the next write raises it again
  (:func:`swath_fe.files.check_interrupt`);
* raised inside an import, where it leaves a C extension half set up
  (matplotlib's Agg at the start of the report: ``generic_type: type
  "RendererAgg" is already registered!``, a RuntimeError of ``__set_name__``,
  or an abort when the interpreter exits): it is held until the import is
  done, by a SIGALRM every :data:`DEFER_SECONDS`, then raised (after
  :data:`MAX_DEFER_SECONDS` at the latest);
* turned into another exception by a library: the command's error is
  replaced by the interrupt, the error kept as its cause.

A second signal while one is pending ends the process at once, as ``timeout``
and batch schedulers expect.

Imports: the standard library, and :mod:`swath_fe.files` (the record of the
interrupt).
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time

from .files import note_interrupt, pending_interrupt

#: How often a signal that came during an import looks again whether the import is done, s.
DEFER_SECONDS = 0.02
#: How long a signal is held for an import at most, s: a command run from a
#: module's top level (the whole run inside an import) still stops.
MAX_DEFER_SECONDS = 5.0

#: time.monotonic() when the pending signal was first held, or None.
_held_since = None

#: The program name of the "stopped at once" line (set by :func:`handled_signals`).
_prog = "swath-fe"


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP (``timeout``, a batch scheduler, a closed terminal):
    handled like Ctrl-C, so the run cleans up (pool workers ended, staging
    directory removed) and exits with status 128 + the signal number."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = int(signum)


def in_import(frame) -> bool:
    """True when ``frame`` (where a signal handler runs) is inside an import
    (a frame of importlib's bootstrap on its stack)."""
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


def on_signal(signum, frame):
    """The handler of SIGTERM, SIGHUP and SIGINT (see the module's text)."""
    if pending_interrupt() is not None:
        # A second signal: the first one is being handled (or was swallowed by
        # a library callback and waits for the next write).  Stop now, as
        # ``timeout`` and batch schedulers expect; the staging directory left
        # behind is removed by the next run, and the pool workers follow their
        # parent (as after SIGKILL).
        name = signal.Signals(signum).name
        os.write(2, f"{_prog}: error: {'interrupted' if signum == signal.SIGINT else 'terminated by ' + name} "
                    "again: stopped at once\n".encode())
        os._exit(128 + signum)
    exc = KeyboardInterrupt() if signum == signal.SIGINT else Terminated(signum)
    # Recorded as well as raised: if this frame is a callback whose exceptions
    # are dropped (h5py's weakref callbacks), the next write raises it again
    # (swath_fe.files.check_interrupt) and the run still stops.
    note_interrupt(exc)
    if in_import(frame):
        # Not inside an import (see the module's text): raised as soon as the
        # import is done, by raise_deferred.
        global _held_since
        _held_since = time.monotonic()
        signal.setitimer(signal.ITIMER_REAL, DEFER_SECONDS)
        return
    raise exc


def raise_deferred(signum, frame):
    """SIGALRM after a signal that came during an import: raise its interrupt
    once the import is done (look again in :data:`DEFER_SECONDS` while it is not)."""
    exc = pending_interrupt()
    if exc is None:
        return
    held = 0.0 if _held_since is None else time.monotonic() - _held_since
    if in_import(frame) and held < MAX_DEFER_SECONDS:
        signal.setitimer(signal.ITIMER_REAL, DEFER_SECONDS)
        return
    raise exc


@contextlib.contextmanager
def handled_signals(prog: str = "swath-fe"):
    """SIGTERM, SIGHUP and SIGINT raise interrupts inside (in the main thread;
    elsewhere only the record is reset), the previous handlers restored after.
    An exception that comes out while an interrupt is pending is replaced by
    the interrupt (raised from it).  ``prog`` names the program in the line of
    a second signal."""
    global _prog, _held_since
    _prog, _held_since = prog, None
    saved = {}
    note_interrupt(None)
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
            saved[sig] = signal.signal(sig, on_signal)
        saved[signal.SIGALRM] = signal.signal(signal.SIGALRM, raise_deferred)
    try:
        yield
    except Exception as exc:
        pending = pending_interrupt()
        if pending is not None:
            # The signal came first and a library turned it into another error
            # (an ImportError of an extension it interrupted): the signal is
            # what ended the run.
            raise pending from exc
        raise
    finally:
        if saved:
            signal.setitimer(signal.ITIMER_REAL, 0.0)  # a deferred interrupt's timer, if any
        for sig, old in saved.items():
            signal.signal(sig, old)
        note_interrupt(None)
