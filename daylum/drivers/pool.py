"""The one process-pool policy of daylum (sensor grids, pictures, cache stages).

* Workers ignore SIGINT: Ctrl-C reaches every process of the terminal's group, and only
  the parent should act on it (no worker prints a KeyboardInterrupt traceback, and no
  worker dies half way through a task, which left ``Pool.map`` waiting for ever).
* On any exception in the parent (KeyboardInterrupt included) the pool is terminated, not
  closed: waiting for the remaining tasks is what made Ctrl-C hang. The exception goes on
  to the CLI, which prints ``daylum: interrupted`` and exits 130; outputs are written only
  after the work, atomically, so the old output stays intact.
* Never more workers than tasks (``--workers 64`` on two sensors starts two processes).
"""

from __future__ import annotations

import contextlib
import os
import signal
from collections.abc import Callable, Iterator


def _ignore_sigint() -> None:
    with contextlib.suppress(ValueError, OSError):
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def _init(initializer, initargs) -> None:
    _ignore_sigint()
    if initializer is not None:
        initializer(*initargs)


def worker_count(requested: int, tasks: int) -> int:
    """Processes worth starting: ``requested`` (0: every core), at most one per task."""
    n = int(requested) or (os.cpu_count() or 1)
    return max(1, min(n, int(tasks)))


def _context():
    import multiprocessing as mp

    try:
        return mp.get_context("fork")
    except ValueError:
        return mp.get_context("spawn")


def forks() -> bool:
    """Whether pool workers are forked from this process (they then inherit its memory: a
    tracing context built here before the pool starts needs neither pickling nor a rebuild
    in each worker)."""
    return _context().get_start_method() == "fork"


def start_pool(nworkers: int, initializer: Callable | None = None, initargs: tuple = ()):
    """A multiprocessing pool whose workers ignore SIGINT (see the module docstring)."""
    ctx = _context()
    # Forked while SIGINT is ignored, so that no worker can see a Ctrl-C before its
    # initializer runs; the initializer ignores it too (workers the pool restarts later).
    try:
        old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread: leave the handler alone
        old = None
    try:
        return ctx.Pool(nworkers, initializer=_init, initargs=(initializer, initargs))
    finally:
        if old is not None:
            signal.signal(signal.SIGINT, old)


def stop_pool(pool, ok: bool) -> None:
    """Close and join ``pool`` after success; terminate it at once after an error."""
    if pool is None:
        return
    if ok:
        pool.close()
    else:
        pool.terminate()
    pool.join()


@contextlib.contextmanager
def worker_pool(nworkers: int, initializer: Callable | None = None,
                initargs: tuple = ()) -> Iterator:
    """``with worker_pool(n, init, args) as pool:`` a pool stopped by :func:`stop_pool`."""
    pool = start_pool(nworkers, initializer, initargs)
    ok = False
    try:
        yield pool
        ok = True
    finally:
        stop_pool(pool, ok)
