"""Process pools whose workers run single-threaded BLAS and never outlive the run,
and the process's own freed memory handed back (:func:`release_free_memory`).

Ground floor of the package: imports nothing of swath_fe.  The strip solver's
section pool, the sweep's local pool and the 3D backend's frequency pool all use
these settings, so a killed run leaves no worker behind (issue 13) and two cores
are not oversubscribed by several multi-threaded BLAS processes.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

_BLAS_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


@contextlib.contextmanager
def single_thread_blas():
    """Single-threaded BLAS for the processes spawned inside (pools of
    section solutions or of sweep variants on two cores)."""
    old = {k: os.environ.get(k) for k in _BLAS_VARS}
    try:
        for k in _BLAS_VARS:
            os.environ[k] = "1"
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


#: The environment variable that sets the processes of every local pool when a run does not
#: (``workers`` unset): the section solutions, the 3D frequencies and a sweep's variants.
WORKERS_ENV = "SWATH_FE_WORKERS"


def env_workers() -> int | None:
    """The processes ``SWATH_FE_WORKERS`` asks for, or None when it is unset or empty.

    Raises
    ------
    ValueError
        When it is set to anything but a whole number >= 1 (named with its value).
    """
    raw = os.environ.get(WORKERS_ENV, "").strip()
    if not raw:
        return None
    try:
        n = int(raw)
    except ValueError:
        n = 0
    if n < 1:
        raise ValueError(f"environment variable {WORKERS_ENV} = {raw!r}: must be a whole number of processes >= 1")
    return n


def local_workers(workers: int | None = None) -> int:
    """Processes of a local pool: ``workers`` if given, else ``SWATH_FE_WORKERS``
    (:func:`env_workers`), else the number of CPUs."""
    if workers:
        return max(1, int(workers))
    return env_workers() or os.cpu_count() or 1


def _watch_parent(parent_pid: int, period: float = 0.25) -> None:
    """Exit this worker as soon as its parent is gone (reparented: getppid changes)."""
    import time

    while True:
        if os.getppid() != parent_pid:
            os._exit(1)
        time.sleep(period)


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    import sys

    print(f"warning: {' '.join(str(message).split())}", file=sys.stderr if file is None else file)


def worker_init(parent_pid: int) -> None:
    """Initializer of every pool worker: die with the parent.

    A parent killed with SIGKILL (or by a scheduler) cannot shut its pool
    down; its spawned workers would be reparented to PID 1 and wait for work
    for ever, and the multiprocessing resource tracker with them (it exits
    when the last process holding its pipe does).  On Linux the kernel sends
    the worker SIGKILL when the parent dies (prctl PR_SET_PDEATHSIG); a daemon
    thread polling ``os.getppid()`` covers other systems and the instant
    before the prctl call.  Ctrl-C reaches the whole process group: the
    workers ignore SIGINT and leave the clean-up to the parent.
    """
    import signal
    import sys
    import threading

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # A warning in a worker is one "warning: <message>" line on the shared
    # stderr, as in the parent (swath_fe.cli); Python's default format adds
    # the file, line and the source line ("  coarse = solve(...)").
    import warnings

    warnings.showwarning = _one_line_warning
    if sys.platform.startswith("linux"):
        with contextlib.suppress(Exception):
            import ctypes

            PR_SET_PDEATHSIG = 1
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    if os.getppid() != parent_pid:
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent_pid,), name="swath-fe-parent-watch", daemon=True).start()


def stop_pool(pool: ProcessPoolExecutor) -> None:
    """Cancel what is queued and end the workers now (not after their tasks)."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(Exception):
            p.terminate()
    for p in procs:
        with contextlib.suppress(Exception):
            p.join(timeout=2.0)
            if p.is_alive():
                p.kill()
                p.join(timeout=1.0)


@contextlib.contextmanager
def process_pool(max_workers: int):
    """A spawned process pool whose workers never outlive the run.

    Workers run single-threaded BLAS (forked children would inherit the
    parent's BLAS thread pool, and several multi-threaded BLAS processes on
    two cores run several times slower than one), exit when the parent dies
    (:func:`worker_init`), and are terminated at once when the block raises
    (an error, Ctrl-C, or SIGTERM turned into an exception by the CLI), instead
    of finishing every queued task first as ``ProcessPoolExecutor.__exit__``
    would.
    """
    with single_thread_blas():
        pool = ProcessPoolExecutor(max_workers=max_workers, mp_context=multiprocessing.get_context("spawn"),
                                   initializer=worker_init, initargs=(os.getpid(),))
        try:
            yield pool
        except BaseException:
            stop_pool(pool)
            raise
        pool.shutdown(wait=True)


def release_free_memory() -> None:
    """Hand the heap's free pages back to the system (glibc ``malloc_trim``;
    a no-op elsewhere).  Called between the pipeline's stages and between the
    passes of the analysis' adaptive grid: glibc keeps the space its heap has
    freed (SWATH 4: 954 MB resident after ``analyse``, of which this returned
    432 MB, in ~10 ms), under every later temporary (the run's peak had been
    1.13 GB, while the databases were written).  A fixed mmap threshold that returns such blocks
    as they are freed did as well for memory but cost 2.9 s more system CPU
    (page faults) in the analysis.  Nothing is computed differently."""
    import ctypes
    import sys

    if not sys.platform.startswith("linux"):
        return
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL("libc.so.6").malloc_trim(0)
