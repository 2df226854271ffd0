"""The one runner protocol of the drivers, the per-worker state, and the local runner.

A driver (sensor grid, picture, annual study, cache stage) cuts its rows (sensors, record
points, camera rays) into chunks and hands them to a runner as *tasks* ``(idx, arg)``: the
rows' indices in the whole set (the random streams are keyed by them) and one value of the
job's own (pass numbers, a chunk number). A *job* is a picklable callable

    job(worker, rows, idx, arg) -> result        rows: the chunk's rows, rows[k] is row idx[k]

that a runner calls once per task, in any process, with that process's :class:`Worker`. A
runner yields the results in task order, as they come (the caller adds each to its sums, so
a round never holds every chunk's result at once). Two runners implement the protocol:
:class:`LocalRunner` (this process, or a pool of forked workers: ``daylum.drivers.pool``) and
``daylum.cluster.DaskRunner`` (a dask.distributed cluster). A runner factory
``make(scene, settings, ctx=None) -> Runner`` is what drivers take as ``runner=``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any, Protocol

import numpy as np

from daylum.drivers import pool
from daylum.trace.integrator import Context

Task = tuple[np.ndarray, Any]


class Job(Protocol):
    """What a task computes (see the module docstring)."""

    def __call__(self, worker: Worker, rows: np.ndarray, idx: np.ndarray, arg: Any) -> Any: ...


class Runner(Protocol):
    """Runs a job's tasks; ``nworkers`` (processes or threads) sets how finely drivers cut
    chunks. ``close(ok)`` stops it: cleanly after success, at once after an error (ok
    false)."""

    nworkers: int

    def map(self, job: Job, rows: np.ndarray, tasks: Sequence[Task]) -> Iterator: ...

    def close(self, ok: bool = True) -> None: ...


RunnerFactory = Callable[..., Runner]


class Worker:
    """The state of one worker process (or of this process): the scene and its tracing
    context, built on first use (or inherited from the parent that built it before
    forking)."""

    def __init__(self, scene, ctx=None):
        self.scene = scene
        self._ctx = ctx
        self._error: tuple | None = None

    def context(self):
        """The tracing context (geometry, materials, lights) of the worker's scene."""
        if self._ctx is None:
            if self._error is not None:  # a scene that failed once fails again: not rebuilt
                raise _rebuilt(*self._error)

            try:
                self._ctx = Context(self.scene)
            except Exception as e:
                self._error = (type(e), str(e))
                raise
        return self._ctx


def _rebuilt(cls, msg):
    try:
        return cls(msg)
    except Exception:  # noqa: BLE001 - an error type that takes other arguments
        return RuntimeError(msg)


# the state of a pool worker process: set by its initializer, one object
_WORKER: Worker | None = None


def _init_worker(scene, ctx) -> None:
    global _WORKER
    _WORKER = Worker(scene, ctx)


def _run_task(task):
    job, rows, idx, arg = task
    return job(_WORKER, rows, idx, arg)


class LocalRunner:
    """Tasks in this process (one worker) or in a pool of ``worker_count`` processes. Where
    workers are forked, the tracing context is built here once, before the pool starts, and
    every worker inherits it; spawned workers build their own from the scene."""

    def __init__(self, scene, settings, ctx=None):

        self.nworkers = settings.nworkers
        self.pool = None
        self.worker = Worker(scene, ctx)
        if self.nworkers > 1:
            if pool.forks():
                ctx = self.worker.context()
            self.pool = pool.start_pool(self.nworkers, _init_worker, (scene, ctx))

    def map(self, job: Job, rows: np.ndarray, tasks: Sequence[Task]) -> Iterator:
        """The tasks' results in task order, as they come."""
        if self.pool is None:
            return (job(self.worker, rows[i], i, a) for i, a in tasks)
        return self.pool.imap(_run_task, [(job, rows[i], i, a) for i, a in tasks],
                              chunksize=1)

    def close(self, ok: bool = True) -> None:

        pool.stop_pool(self.pool, ok)
        self.pool = None


def local_runner(scene, settings, ctx=None) -> LocalRunner:
    """The default runner factory: :class:`LocalRunner`."""
    return LocalRunner(scene, settings, ctx)
