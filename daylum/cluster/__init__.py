"""Sensor grids on a dask.distributed cluster, with the numbers of a local run.

    from daylum.cluster import dask_runner
    runner = dask_runner(scheduler="tcp://10.0.0.5:8786", paths=["floor.rad", "sky.rad"])
    res = daylum.drivers.irradiance(scene, sensors, runner=runner, samples=512)

``package``: the scene as its resolved files keyed by content hash, rebuilt on workers;
``worker``: the worker-side scene cache and the chunk task; ``runner``: DaskRunner (the
runner protocol of ``daylum.drivers.runner``), ChunkError. dask is
imported only when a runner is made. See docs/cluster.md.
"""

from __future__ import annotations

from daylum.cluster import package, runner
from daylum.cluster.runner import dask_runner as _make


def dask_runner(client=None, **kw):
    """A runner factory for daylum.drivers.irradiance (see daylum.cluster.runner.dask_runner)."""

    return _make(client, **kw)


def __getattr__(name):
    if name in ("ChunkError", "DaskRunner", "connect"):

        return getattr(runner, name)
    if name in ("ScenePackage", "pack"):

        return getattr(package, name)
    raise AttributeError(name)


__all__ = ["dask_runner", "ChunkError", "DaskRunner", "connect", "ScenePackage", "pack"]
