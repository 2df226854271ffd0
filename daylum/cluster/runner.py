"""Sensor chunks on a dask.distributed cluster, with the interface of the local runner.

``daylum.drivers.irradiance(scene, sensors, runner=dask_runner(...))`` drives the passes as
a local run does; ``DaskRunner`` implements the runner protocol of
``daylum.drivers.runner``: ``map(job, rows, tasks)`` sends each chunk (the job, its rows,
their indices, the task's value) to the cluster and yields the chunks' results in task order
as they arrive, so progress follows completed chunks. The scene travels once per worker as a
dependency (a ScenePackage held by one small task, recomputed by dask if the worker holding
it is lost). Lost workers cost only their chunks: dask recomputes them elsewhere;
``retries`` re-runs chunks that raised unexpected errors. A chunk that fails raises
ChunkError naming its sensors, and nothing is written.
"""

from __future__ import annotations

import itertools
import os
import uuid

import numpy as np

from daylum.cluster.package import pack
from daylum.cluster.worker import hold, run_chunk
from daylum.errors import DaylumError, UsageError

CONNECT_TIMEOUT = float(os.environ.get("DAYLUM_SCHEDULER_TIMEOUT", "20"))  # seconds to connect
WORKER_TIMEOUT = 60.0  # seconds to wait for a first worker


class ChunkError(DaylumError):
    """A chunk of sensors failed on the cluster; ``sensors`` (k,) are their 0-based indices."""

    def __init__(self, message, file=None, line=None, sensors=None, worker=None, cause=None):
        super().__init__(message, file, line)
        self.sensors = np.asarray(sensors if sensors is not None else [], dtype=np.int64)
        self.worker = worker
        self.cause = cause


def describe_sensors(idx, sensors=None, n=None) -> str:
    """'sensors 1-128 of 1000 (first at x y z)': 1-based positions in the input, compact."""
    idx = np.asarray(idx, dtype=np.int64)
    runs, start = [], None
    for a, b in itertools.zip_longest(idx, idx[1:]):
        start = a if start is None else start
        if b is None or b != a + 1:
            runs.append(f"{start + 1}" if start == a else f"{start + 1}-{a + 1}")
            start = None
    text = ", ".join(runs[:4]) + (f", ... ({len(idx)} sensors)" if len(runs) > 4 else "")
    word = "sensor" if len(idx) == 1 else "sensors"
    out = f"{word} {text}" + (f" of {n}" if n else "")
    if sensors is not None and len(idx):
        x, y, z = sensors[idx[0], :3]
        out += f" (first at {x:g} {y:g} {z:g})"
    return out


def connect(address: str, timeout: float | None = None):
    """A dask Client of the scheduler at ``address`` (tcp://HOST:PORT); UsageError if not."""
    from distributed import Client
    from distributed.comm.addressing import parse_address, parse_host_port
    from distributed.comm.registry import get_backend

    timeout = CONNECT_TIMEOUT if timeout is None else timeout
    try:  # checked first: a Client made from a bad address hangs on exit
        scheme, loc = parse_address(address)
        get_backend(scheme)
        if scheme in ("tcp", "tls", "ws", "wss"):
            parse_host_port(loc)
    except ValueError as e:
        raise UsageError(f"bad dask scheduler address '{address}' (give tcp://HOST:PORT): "
                         f"{e}") from None
    try:
        return Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError) as e:
        raise UsageError(f"cannot reach the dask scheduler at {address}: {e}") from None


class DaskRunner:
    """Runs chunk tasks on a dask cluster (the runner protocol of ``daylum.drivers.runner``).

    ``nworkers`` (threads of the cluster) sets how finely the driver cuts chunks.
    """

    def __init__(self, scene, settings, ctx=None, *, client, package, retries: int = 2,
                 own_client: bool = False):

        self.client = client
        self.package = package
        self.retries = int(retries)
        self.own_client = own_client
        self.run_id = uuid.uuid4().hex[:12]
        self.calls = 0
        self._live: list = []
        try:
            client.wait_for_workers(1, timeout=WORKER_TIMEOUT)
        except (TimeoutError, OSError):
            self.close()
            raise UsageError(f"no dask workers joined the scheduler {client.scheduler.address} "
                             f"within {WORKER_TIMEOUT:g} s") from None
        self.nworkers = max(1, sum(client.nthreads().values()))
        self._pkg = client.submit(hold, package, key=f"daylum-scene-{package.key}", pure=False)

    def map(self, job, rows, tasks):
        """``job``'s result per task (idx, value), yielded in task order."""

        self.calls += 1
        keys = [f"daylum-chunk-{self.run_id}-{self.calls}-{k}" for k in range(len(tasks))]
        futs = self.client.map(
            run_chunk, [self._pkg] * len(tasks), [job] * len(tasks),
            [rows[i] for i, _ in tasks], [np.asarray(i, dtype=np.int64) for i, _ in tasks],
            [p for _, p in tasks], key=keys, retries=self.retries, pure=False)
        self._live = futs
        return self._ordered(futs, tasks, rows)

    def _ordered(self, futs, tasks, sensors):
        from distributed import as_completed

        pos = {f.key: k for k, f in enumerate(futs)}
        ready: dict[int, np.ndarray] = {}
        nxt = 0
        try:
            for fut in as_completed(futs, loop=self.client.loop):
                k = pos[fut.key]
                try:
                    # waits if the result was lost with its worker meanwhile (recomputed)
                    status, value = fut.result()
                except Exception as exc:  # noqa: BLE001 - the chunk's own error, reported
                    self._raise_failed(fut, exc, tasks[k][0], sensors)
                if status != "ok":
                    self._raise_error(value, tasks[k][0], sensors, fut)
                ready[k] = value
                futs[k] = None  # let the cluster forget the result
                while nxt in ready:
                    yield ready.pop(nxt)
                    nxt += 1
        finally:
            self._cancel(futs)  # only this call's futures (a later call may be running)

    def _raise_error(self, info, idx, sensors, fut):
        what = describe_sensors(idx, sensors, len(sensors))
        raise ChunkError(f"{info['message']} (computing {what} on the dask cluster)",
                         info["file"], info["line"], sensors=idx, cause=info["type"])

    def _raise_failed(self, fut, exc, idx, sensors):
        import traceback

        what = describe_sensors(idx, sensors, len(sensors))
        name = type(exc).__name__
        if fut.status == "cancelled" or name == "CancelledError":
            msg = f"{what}: the chunk was cancelled on the dask cluster"
        elif name == "KilledWorker":
            msg = (f"{what}: the dask workers computing them died repeatedly ({exc}); "
                   "they may run out of memory")
        else:
            last = traceback.extract_tb(exc.__traceback__)[-1:]
            at = f" at {os.path.basename(last[0].filename)}:{last[0].lineno}" if last else ""
            msg = f"{what} failed on the dask cluster after {self.retries} retries: " \
                  f"{name}: {exc}{at}"
        raise ChunkError(msg, sensors=idx, cause=name) from None

    def _cancel(self, futs):
        live = [f for f in futs if f is not None and not f.done()]
        if live:
            try:
                self.client.cancel(live)
            except Exception:  # noqa: BLE001 - the cluster may be gone already
                pass

    def cancel(self):
        """Cancel the chunks of the last ``run`` that are still queued or running."""
        self._cancel(self._live)
        self._live = []

    def close(self, ok: bool = True):
        """Cancel what is still running; close the client if this runner opened it.

        After an error or Ctrl-C (``ok`` false) the client gets two seconds to close.
        """
        self.cancel()
        self._pkg = None
        if self.own_client:
            if ok:
                self.client.close()
            else:
                try:
                    self.client.close(timeout=2)
                except Exception:  # noqa: BLE001 - leaving anyway; the scheduler cleans up
                    pass


def dask_runner(client=None, *, scheduler: str | None = None, paths=(),
                allow_exec: bool = False, search_path=None, retries: int = 2, package=None):
    """A runner factory for ``daylum.drivers.irradiance(..., runner=...)`` using dask.

    Give a ``client`` (distributed.Client) or a ``scheduler`` address; ``paths``,
    ``allow_exec`` and ``search_path`` are what the scene was loaded with (its files are
    packed from them and the loaded scene), or give a ``package`` made by
    ``daylum.cluster.package.pack`` beforehand. A runner made from ``scheduler`` opens its own
    client and closes it when the run ends.
    """

    if client is None and not scheduler:
        raise UsageError("give a dask client or a scheduler address")
    if package is None and not paths:
        raise UsageError("give the scene's paths (or a package) to send it to the cluster")
    packs: list = []  # (scene, package) of the scenes seen

    def make(scene, settings, ctx=None):
        pkg = package or next((p for s, p in packs if s is scene), None)
        if pkg is None:
            pkg = pack(scene, paths, allow_exec=allow_exec, search_path=search_path)
            packs.append((scene, pkg))
        if client is not None:
            return DaskRunner(scene, settings, ctx, client=client, package=pkg, retries=retries)
        own = connect(scheduler)
        return DaskRunner(scene, settings, ctx, client=own, package=pkg, retries=retries,
                          own_client=True)

    return make
