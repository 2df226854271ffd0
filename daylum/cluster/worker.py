"""Worker side: the scene built once per worker process (cached by content hash), chunks.

``run_chunk`` is the dask task. The first chunk of a scene on a worker process writes the
package's files to a private folder, rebuilds the Scene and keeps it with its tracing
context in a ``daylum.drivers.runner.Worker``, the per-worker state of local runs; later
chunks of the same scene (same hash) reuse it. The chunk itself is the driver's job (the
object local runs call), so the numbers are the same bits.
"""

from __future__ import annotations

import atexit
import os
import shutil
import sys
import tempfile
import threading
import traceback
from collections import OrderedDict
from pathlib import Path

import numpy as np

from daylum.cluster.package import rebuild, unmirror
from daylum.drivers.runner import Worker
from daylum.errors import DaylumError

MAX_SCENES = 3  # scenes kept per worker process (least recently used dropped)

_CACHE: OrderedDict = OrderedDict()  # package key -> _Entry
_LOCK = threading.Lock()
STATS = {"builds": 0, "chunks": 0, "pid": os.getpid(), "built": {}}  # built: key -> count
_ROOT: list[Path] = []
_ROOT_LOCK = threading.Lock()


class _Entry:
    def __init__(self, worker, root: Path):
        self.worker = worker  # daylum.drivers.runner.Worker: the scene and its context
        self.root = root
        self.lock = threading.Lock()  # one chunk at a time on a context


def _root() -> Path:
    """This process's private folder for scene files (removed at exit)."""
    with _ROOT_LOCK:
        if not _ROOT or STATS["pid"] != os.getpid():
            STATS.update(pid=os.getpid(), builds=0, chunks=0, built={})
            _CACHE.clear()
            _remove_stale()
            _tune_malloc()
            _ROOT[:] = [Path(tempfile.mkdtemp(prefix=f"daylum-cluster-{os.getpid()}-"))]
            atexit.register(shutil.rmtree, _ROOT[0], True)
        return _ROOT[0]


def _remove_stale() -> None:
    """Remove the folders of worker processes that died without cleaning up (killed)."""
    for d in Path(tempfile.gettempdir()).glob("daylum-cluster-*-*"):
        try:
            pid = int(d.name.split("-")[2])
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(d, True)
        except (ValueError, IndexError, OSError):
            pass


def folder_of(pkg) -> Path:
    """The folder a package's files are written to in this process."""
    return _root() / pkg.key[:16]


def _tune_malloc() -> None:
    """Undo the dask nanny's MALLOC_TRIM_THRESHOLD_ for the tracer's large numpy arrays.

    The nanny starts workers with MALLOC_TRIM_THRESHOLD_=65536, which also freezes glibc's
    mmap threshold at 128 kB: every wavefront array is then mapped and unmapped afresh
    (page faults each time), about 25 % more CPU per chunk here. Fixed thresholds at
    glibc's own dynamic maxima (32 MB mmap, 64 MB trim) restore local speed.
    """
    if "MALLOC_TRIM_THRESHOLD_" not in os.environ or not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL("libc.so.6")
        libc.mallopt(-3, 32 << 20)  # M_MMAP_THRESHOLD
        libc.mallopt(-1, 64 << 20)  # M_TRIM_THRESHOLD
    except (OSError, AttributeError):  # not glibc
        pass


def entry(pkg) -> _Entry:
    """The cached context of ``pkg`` in this process, built on first use."""

    folder = folder_of(pkg)
    with _LOCK:
        e = _CACHE.get(pkg.key)
        if e is not None:
            _CACHE.move_to_end(pkg.key)
            return e
        try:
            scene = rebuild(pkg, folder)
            e = _Entry(Worker(scene), folder)
        except BaseException:
            shutil.rmtree(folder, True)
            raise
        STATS["builds"] += 1
        STATS["built"][pkg.key] = STATS["built"].get(pkg.key, 0) + 1
        _CACHE[pkg.key] = e
        while len(_CACHE) > MAX_SCENES:
            _, old = _CACHE.popitem(last=False)
            shutil.rmtree(old.root, True)
        return e


def hold(pkg):
    """The dask task that keeps a package (its data travels once to each worker)."""
    return pkg


def run_chunk(pkg, job, rows, idx, arg):
    """("ok", the job's result) or ("error", details) for one chunk (``job(worker, rows, idx,
    arg)``, see ``daylum.drivers.runner``).

    rows : (len(idx), ...) the chunk's rows; idx : (k,) int their indices in the whole set
    (the random streams are keyed by them). Errors daylum reports (bad scene, function file
    errors) come back as values, since retrying them cannot help; anything else raises and is
    retried by dask.
    """

    idx = np.asarray(idx, dtype=np.int64)
    try:
        e = entry(pkg)
        with e.lock:  # one chunk at a time on a context
            out = job(e.worker, rows, idx, arg)
        STATS["chunks"] += 1
        return ("ok", out)
    except DaylumError as err:
        return ("error", _describe(err, folder_of(pkg)))


def _describe(err, root: Path) -> dict:
    """A picklable description of a DaylumError (file names mapped back to the driver's)."""

    base = str(root / "f")

    def back(text):
        return text.replace(base, "") if text else text

    file = err.file
    if file:
        file = unmirror(root, file) or file
    return {"type": type(err).__name__, "message": back(err.message), "file": file,
            "line": err.line, "text": back(str(err)),
            "where": "".join(traceback.format_tb(err.__traceback__, limit=-1)).strip()}


def stats() -> dict:
    """This process's counters (tests, benchmarks): builds, built per key, chunks, pid,
    scenes (keys cached now), cpu (CPU seconds of the process so far)."""
    import time

    return dict(STATS, built=dict(STATS["built"]), scenes=list(_CACHE),
                cpu=time.process_time())
