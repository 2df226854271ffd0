"""Sensor grids and rays: the public entry points of the drivers.

    res = daylum.drivers.irradiance(scene, sensors, **settings)    # GridResult
    res = daylum.drivers.radiance(scene, org, dirs, **settings)    # RadianceResult

A grid runs passes of paths per sensor (``daylum.drivers.passes``) as tasks of a runner
(``daylum.drivers.runner``: this process, a local pool, or a dask cluster), with an
irradiance cache first for dense grids (``daylum.drivers.cache``). Settings:
``daylum.trace.settings.Settings``; the same seed gives the same numbers for any number of
workers.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from daylum.core.rng import lane_keys
from daylum.drivers import cache as stages
from daylum.drivers.passes import CHUNK_LANES, SensorPaths, passes
from daylum.drivers.pool import worker_count
from daylum.drivers.result import GridResult, RadianceResult
from daylum.drivers.runner import Worker, local_runner
from daylum.errors import UsageError
from daylum.trace.bounds import bound_unseen
from daylum.trace.integrator import trace_rays
from daylum.trace.settings import make_settings

use_cache = stages.use_cache


def _checked_sensors(sensors) -> np.ndarray:
    """Sensors (n, 6) as float64 with unit directions; UsageError for bad numbers."""
    sensors = np.array(sensors, dtype=np.float64).reshape(-1, 6)
    norm = np.linalg.norm(sensors[:, 3:6], axis=1)
    if not (np.all(np.isfinite(sensors)) and np.all(norm > 0)):

        raise UsageError("sensors must be finite numbers with non-zero directions")
    sensors[:, 3:6] /= norm[:, None]  # as rtrace: the direction's length does not matter
    return sensors


def irradiance(scene, sensors, progress=None, ctx=None, runner=None, **kw) -> GridResult:
    """Irradiance at sensors (n, 6) x y z dx dy dz; ``progress(done, total)`` optional.

    ``runner(scene, settings, ctx)`` makes the runner of the chunk tasks (default
    ``daylum.drivers.runner.local_runner``: this process or a local pool), e.g.
    ``daylum.cluster.dask_runner(...)``. ``ctx``: a tracing context already built.
    """
    settings = make_settings(**kw)
    sensors = _checked_sensors(sensors)
    n = len(sensors)
    t0 = time.perf_counter()
    if runner is None and settings.nworkers > 1:  # never more processes than sensors

        settings = replace(settings, workers=worker_count(settings.workers, n))
    if use_cache(settings, n):
        stages.prepare()
    run = (runner or local_runner)(scene, settings, ctx)
    ok = False
    try:
        acc, records = _sensor_passes(run, sensors, settings, progress, t0)
        ok = True
    finally:
        run.close(ok)
    info = settings.as_dict()
    info["cache_records"] = records
    info["timed_out"] = acc.timed_out

    lux_stderr, raised = bound_unseen(scene, np.sqrt(acc.var_lux_mean), acc.nb * settings.batch)
    info["notes"] = [f"{raised} sensors saw no light from glows with maxrad 0 (never sampled "
                     "directly): their error is an upper bound of what those glows could add, "
                     "not 0 (give the glow a maxrad to sample it)"] if raised else []
    return GridResult(rgb=acc.mean, rgb_stderr=np.sqrt(acc.var_mean), lux=acc.lux,
                      lux_stderr=lux_stderr, samples=acc.nb * settings.batch,
                      seconds=time.perf_counter() - t0, settings=info)


def _sensor_passes(run, sensors, settings, progress, t0):
    """The grid's passes (an irradiance cache first where ``use_cache``): (Acc, records)."""
    n = len(sensors)
    cache = None
    offset = 0
    if use_cache(settings, n):
        # one bar over both phases: the records' work, then the sensors' first passes
        first = n * max(2, -(-settings.samples // settings.batch))
        seen = [0]

        def rec_progress(done, total):
            seen[0] = done
            progress(done, total + first)

        cache = stages.build(run, sensors, settings,
                             progress=rec_progress if progress else None)
        offset = seen[0]
    sens_progress = progress
    if progress is not None and offset:
        def sens_progress(done, total):
            progress(done + offset, total + offset)
    acc = passes(run, sensors, SensorPaths(settings, cache), sens_progress, t0)
    return acc, len(cache) if cache is not None else 0


def trace_radiance(ctx, org, dirs, settings, tmax=None, cache=None) -> RadianceResult:
    """Radiance along rays (org, unit dirs (n, 3)) in this process: ``settings.samples``
    paths per ray in passes (the batches of the error estimate); see :func:`radiance`."""

    t0 = time.perf_counter()
    n = len(org)
    spp = settings.samples
    npass = max(2, min(spp, 8))
    per_pass = max(1, -(-spp // npass))
    sums = np.zeros((n, 3))
    sq = np.zeros((n, 3))
    step = max(1, CHUNK_LANES // per_pass)
    for p in range(npass):
        acc = np.zeros((n, 3))
        for a in range(0, n, step):
            idx = np.arange(a, min(n, a + step))
            si = np.repeat(idx, per_pass)
            ji = np.tile(np.arange(per_pass), len(idx))
            keys = lane_keys(settings.seed, si, np.full(len(si), p), ji)
            tm = None if tmax is None else np.broadcast_to(np.asarray(tmax, float), (n,))[si]
            est = trace_rays(ctx, org[si], dirs[si], keys, settings, tmax=tm, cache=cache)
            acc[idx] = est.reshape(len(idx), per_pass, 3).mean(axis=1)
        sums += acc
        sq += acc**2
    mean = sums / npass
    var = np.maximum(sq / npass - mean**2, 0)
    return RadianceResult(rgb=mean, rgb_stderr=np.sqrt(var / max(npass - 1, 1)),
                          samples=np.full(n, npass * per_pass), seconds=time.perf_counter() - t0,
                          settings=settings.as_dict())


def radiance(scene, org, dirs, ctx=None, tmax=None, irr_cache=None, **kw) -> RadianceResult:
    """Radiance along rays (org, dirs (n, 3)): ``samples`` paths per ray in passes, in this
    process.

    tmax : optional (n,) distance limit of the first segment (rpict's aft clipping plane):
    a ray with nothing closer than tmax is black. irr_cache : an IrradianceCache at which
    paths end at their first plain diffuse hit (``daylum.drivers.cache.build``).
    """

    settings = make_settings(**kw)
    org = np.ascontiguousarray(org, dtype=np.float64).reshape(-1, 3)
    dirs = np.ascontiguousarray(dirs, dtype=np.float64).reshape(-1, 3)
    dirs = dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
    ctx = Worker(scene, ctx).context()
    return trace_radiance(ctx, org, dirs, settings, tmax=tmax, cache=irr_cache)
