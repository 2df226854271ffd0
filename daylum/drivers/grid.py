"""Sensor grids: passes of paths per sensor, batch-means errors, target error, workers.

A pass gives every active sensor ``batch`` paths; its mean is one batch. The estimate is the
mean over batches, its standard error the spread of the batch means / sqrt(batches). Passes
continue for sensors above ``target_error`` until ``max_samples`` or ``time_limit``. Work is
split into chunks of sensors; random streams are keyed by (seed, sensor, pass, sample), so
results do not depend on chunking or on the number of workers.
"""

from __future__ import annotations

import time

import numpy as np

from daylum.drivers.result import GridResult, RadianceResult
from daylum.trace.settings import make_settings
from daylum.units import rgb_to_lux

CHUNK_LANES = 1 << 15  # paths traced together in one wavefront (2^16: +80 MB a process, no faster)
PROGRESS_STEPS = 12  # chunks per round at least, when a progress bar is shown


def _sensor_chunk(ctx, sensors, idx, passes, settings):
    """Batch sums (len(idx), len(passes), 3) of sensors idx for the given pass numbers.

    With a cache stage in ``settings.stage`` (``daylum.trace.cache``): probe points or record
    radii for rows idx, records' E_rest batch sums, or (gather) the batch sums with the
    sensors' use of the records: (sums, (sensor, record, lux weight) arrays)."""
    from daylum.trace.integrator import trace_sensors
    from daylum.trace.rng import sensor_streams

    stage = settings.stage
    if stage is not None and stage.kind == "basis":  # daylight coefficients (trace.basis)
        from daylum.trace.basis import basis_chunk

        return basis_chunk(ctx, sensors, idx, passes, settings)
    if stage is not None and stage.kind in ("probe", "probe_rays", "radius"):
        from daylum.trace import cache

        if stage.kind == "probe":
            return cache.probe(ctx, sensors, idx, settings.seed, stage.probes)
        if stage.kind == "probe_rays":
            return cache.probe_rays(ctx, sensors, idx)
        return cache.radius(ctx, sensors, idx, settings.seed)
    b = settings.batch
    ns, npass = len(idx), len(passes)
    si, keys, qmc = sensor_streams(settings.seed, idx, passes, b)
    P = sensors[si, :3]
    N = sensors[si, 3:6]
    rest = stage is not None and stage.kind == "record"
    gcache = stage.cache if stage is not None and stage.kind == "gather" else None
    log = [] if gcache is not None else None
    est = trace_sensors(ctx, P, N, keys, settings, qmc=qmc,
                        sensor_nee=not rest, rest_only=rest, cache=gcache, log=log)
    sums = est.reshape(ns, npass, b, 3).sum(axis=2)
    if log is None:
        return sums
    return sums, _usage(log, idx, npass * b, len(gcache))


def _usage(log, idx, lanes_per_sensor, nrec):
    """The sensors' summed weights on each record: (sensor, record, weight) arrays."""
    lane, rec, g = _joined(log)
    pos, rec, tot = _sum_pairs(lane // lanes_per_sensor, rec, g, nrec)
    return np.asarray(idx)[pos], rec, tot


def _joined(triples):
    """(a, b, c) arrays: the concatenation of a list of (a, b, c) array triples."""
    if not triples:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    return tuple(np.concatenate([t[k] for t in triples]) for k in range(3))


def _sum_pairs(a, b, w, nb):
    """Weights w summed over equal (a, b) pairs (b < nb): (a, b, sum) for each pair."""
    key = np.asarray(a, np.int64) * nb + b
    u, inv = np.unique(key, return_inverse=True)
    return u // nb, u % nb, np.bincount(inv.reshape(-1), weights=w)


# --------------------------------------------------------------------------- workers
_W: dict = {}


def _worker_init(scene, settings, ctx=None):
    """A worker's tracing context: ``ctx`` if the parent built it before forking the pool,
    else built here from the scene."""
    from daylum.trace.integrator import Context

    if ctx is not None:
        _W["ctx"] = ctx
        return
    try:
        ctx = Context(scene)
    except Exception as e:  # a failing pool initializer is restarted for ever: keep the
        _W["error"] = (type(e), str(e))  # error and raise it from every task instead
        return
    ctx.rr_depth = settings.rr_depth
    _W["ctx"] = ctx


def _worker_task(args):
    if "error" in _W:
        cls, msg = _W["error"]
        try:
            err = cls(msg)
        except Exception:
            err = RuntimeError(msg)
        raise err
    sensors, idx, passes, settings = args
    return _sensor_chunk(_W["ctx"], sensors, idx, passes, settings)


class _Runner:
    """Runs chunks in this process or in a pool of workers. The tracing context is built
    once, here, before the pool forks, and the workers inherit it (where workers are
    spawned, not forked, each builds its own from the scene)."""

    def __init__(self, scene, settings, ctx=None):
        self.settings = settings
        self.pool = None
        self.ctx = ctx
        if settings.nworkers > 1:
            from daylum.drivers.pool import forks, start_pool

            args = (scene, settings)
            if forks():
                if ctx is None:
                    from daylum.trace.integrator import Context

                    self.ctx = ctx = Context(scene)
                    ctx.rr_depth = settings.rr_depth
                args = (scene, settings, ctx)
            self.pool = start_pool(settings.nworkers, _worker_init, args)
        elif ctx is None:
            from daylum.trace.integrator import Context

            self.ctx = Context(scene)
            self.ctx.rr_depth = settings.rr_depth

    def run(self, sensors, tasks):
        """The tasks' results in task order, as they come (an iterator: the caller adds each
        to its sums, so a round never holds every chunk's batches at once)."""
        if self.pool is None:
            return (_sensor_chunk(self.ctx, sensors, i, p, self.settings) for i, p in tasks)
        return self.pool.imap(_worker_task, [(sensors, i, p, self.settings) for i, p in tasks],
                              chunksize=1)

    def close(self, ok: bool = True):
        from daylum.drivers.pool import stop_pool

        stop_pool(self.pool, ok)


def _close(runner, ok: bool) -> None:
    """Stop a runner: at once after an error or Ctrl-C (runners without ``ok`` just close)."""
    import inspect

    if "ok" in inspect.signature(runner.close).parameters:
        runner.close(ok=ok)
    else:
        runner.close()


def _chunks(active, npass, settings, nworkers, min_chunks=1):
    lanes_per_sensor = npass * settings.batch
    per = max(1, CHUNK_LANES // lanes_per_sensor)
    if nworkers > 1:
        per = max(1, min(per, -(-len(active) // (2 * nworkers))))
    per = max(1, min(per, -(-len(active) // min_chunks)))
    return [active[a:a + per] for a in range(0, len(active), per)]


def irradiance(scene, sensors, progress=None, ctx=None, runner=None, **kw) -> GridResult:
    """Irradiance at sensors (n, 6); see module docstring. ``progress(done, total)`` optional.

    ``runner(scene, settings, ctx)`` makes the object that runs chunk tasks (default: this
    process or a local pool), e.g. ``daylum.cluster.dask_runner(...)``: it has ``run(sensors,
    tasks)`` (batch sums per task, in task order), ``close()`` and a ``settings`` attribute
    (the settings its tasks use), and may set ``nworkers``.
    """
    from dataclasses import replace

    settings = make_settings(**kw)
    sensors = np.array(sensors, dtype=np.float64).reshape(-1, 6)
    norm = np.linalg.norm(sensors[:, 3:6], axis=1)
    if not (np.all(np.isfinite(sensors)) and np.all(norm > 0)):
        from daylum.errors import UsageError

        raise UsageError("sensors must be finite numbers with non-zero directions")
    sensors[:, 3:6] /= norm[:, None]  # as rtrace: the direction's length does not matter
    n = len(sensors)
    t0 = time.perf_counter()
    if runner is None and settings.nworkers > 1:  # never more processes than sensors
        from daylum.drivers.pool import worker_count

        settings = replace(settings, workers=worker_count(settings.workers, n))
    runner = (runner or _Runner)(scene, settings, ctx)
    nworkers = getattr(runner, "nworkers", settings.nworkers)
    records = 0
    ok = False
    try:
        run_settings = settings
        offset = 0
        if use_cache(settings, n):
            from daylum.trace import cache

            # one bar over both phases: the records' work, then the sensors' first passes
            first = n * max(2, -(-settings.samples // settings.batch))
            seen = [0]

            def rec_progress(done, total):
                seen[0] = done
                progress(done, total + first)

            gc_ = cache.build(runner, sensors, settings, nworkers,
                              progress=rec_progress if progress else None)
            offset = seen[0]
            if gc_ is not None:
                records = len(gc_)
                run_settings = replace(settings, stage=cache.Stage("gather", gc_))
        runner.settings = run_settings
        sens_progress = progress
        if progress is not None and offset:
            def sens_progress(done, total):
                progress(done + offset, total + offset)
        acc = _passes(runner, sensors, run_settings, nworkers, sens_progress, t0)
        ok = True
    finally:
        _close(runner, ok)
    info = settings.as_dict()
    info["cache_records"] = records
    info["timed_out"] = acc.timed_out
    from daylum.trace.bounds import bound_unseen

    lux_stderr, raised = bound_unseen(scene, np.sqrt(acc.var_lux_mean), acc.nb * settings.batch)
    info["notes"] = [f"{raised} sensors saw no light from glows with maxrad 0 (never sampled "
                     "directly): their error is an upper bound of what those glows could add, "
                     "not 0 (give the glow a maxrad to sample it)"] if raised else []
    return GridResult(rgb=acc.mean, rgb_stderr=np.sqrt(acc.var_mean), lux=acc.lux,
                      lux_stderr=lux_stderr, samples=acc.nb * settings.batch,
                      seconds=time.perf_counter() - t0, settings=info)


def use_cache(settings, nsensors: int | None = None) -> bool:
    """Whether a grid of nsensors sensors (None: a picture) uses the irradiance cache: never
    without interreflection or with ``cache`` "off"; "auto" means on for pictures and for
    grids of ``cache.AUTO_SENSORS`` sensors or more."""
    if settings.direct_only or settings.bounces < 1 or settings.cache == "off":
        return False
    if settings.cache == "on" or nsensors is None:
        return True
    from daylum.trace.cache import AUTO_SENSORS

    return nsensors >= AUTO_SENSORS


class _Acc:
    """Batch-mean sums of a set of rows: mean (n, 3), var_mean (n, 3) its variance, lux (n,)
    and var_lux_mean (n,), nb (n,) batches; with a cache, the record noise is included."""

    def __init__(self, n):
        self.sums = np.zeros((n, 3))
        self.sq = np.zeros((n, 3))
        self.sq_lux = np.zeros(n)
        self.nb = np.zeros(n, int)
        self.use = []
        self.timed_out = False  # the time limit ended the sampling

    def add(self, idx, r, batch):
        if isinstance(r, tuple):
            r, use = r
            self.use.append(use)
        m = r / batch  # batch means
        self.sums[idx] += m.sum(axis=1)
        self.sq[idx] += (m**2).sum(axis=1)
        self.sq_lux[idx] += (rgb_to_lux(m) ** 2).sum(axis=1)
        self.nb[idx] += m.shape[1]

    def lux_and_var(self, rows):
        """Mean lux (k,) of rows and the variance of that mean (k,), from the batches."""
        nb = self.nb[rows]
        lux = rgb_to_lux(self.sums[rows] / nb[:, None])
        return lux, np.maximum(self.sq_lux[rows] / nb - lux**2, 0) / np.maximum(nb - 1, 1)

    def finish(self, batch, cache=None):
        nb = self.nb
        self.mean = self.sums / nb[:, None]
        self.var_mean = np.maximum(self.sq / nb[:, None] - self.mean**2, 0.0) / \
            np.maximum(nb - 1, 1)[:, None]
        self.lux, self.var_lux_mean = self.lux_and_var(slice(None))
        self.var_cache_lux = np.zeros(len(nb))
        if cache is not None and self.use:
            s, rec, G = _sum_pairs(*_joined(self.use), len(cache))
            c = G / (nb[s] * batch)  # the sensor mean's weight on the record
            n = len(nb)
            self.var_cache_lux = np.bincount(s, weights=c**2 * cache.var_lux[rec], minlength=n)
            self.var_lux_mean = self.var_lux_mean + self.var_cache_lux
            for ch in range(3):
                self.var_mean[:, ch] += np.bincount(s, weights=c**2 * cache.var[rec, ch],
                                                    minlength=n)
        return self


def _passes(runner, rows, settings, nworkers, progress=None, t0=None) -> _Acc:
    """Passes over rows (n, 6) until each reaches settings.target_error (see module doc)."""
    t0 = time.perf_counter() if t0 is None else t0
    n = len(rows)
    acc = _Acc(n)
    first = max(2, -(-settings.samples // settings.batch))
    cap = max(first, settings.max_samples // settings.batch)
    active = np.arange(n)
    npass = first
    done_pass = 0
    total_work = n * first
    work = 0
    while len(active):
        passes = np.arange(done_pass, done_pass + npass)
        # a progress bar gets at least PROGRESS_STEPS chunks per round to move through
        # (the numbers do not depend on the chunks)
        tasks = [(c, passes) for c in _chunks(active, npass, settings, nworkers,
                                              PROGRESS_STEPS if progress else 1)]
        results = runner.run(rows, tasks)
        for (idx, _), r in zip(tasks, results):
            acc.add(idx, r, settings.batch)
            work += len(idx) * npass
            if progress is not None:
                progress(work, max(total_work, work))
        done_pass += npass
        if settings.target_error <= 0:
            break
        if settings.time_limit and time.perf_counter() - t0 > settings.time_limit:
            acc.timed_out = True
            break
        mean_lux, var = acc.lux_and_var(active)
        need = (np.sqrt(var) > settings.target_error * np.abs(mean_lux)) & (acc.nb[active] < cap)
        active = active[need]
        npass = min(done_pass, cap - done_pass)
        if npass <= 0:
            break
        total_work = work + len(active) * npass
    stage = settings.stage
    return acc.finish(settings.batch, stage.cache if stage is not None else None)


def radiance(scene, org, dirs, ctx=None, tmax=None, irr_cache=None, **kw) -> RadianceResult:
    """Radiance along rays (org, dirs (n, 3)): ``samples`` paths per ray in passes.

    tmax : optional (n,) distance limit of the first segment (rpict's aft clipping plane):
    a ray with nothing closer than tmax is black. irr_cache : an IrradianceCache
    (``image_cache``) at which paths end at their first plain diffuse hit.
    """
    from daylum.trace.integrator import Context, trace_rays
    from daylum.trace.rng import lane_keys

    settings = make_settings(**kw)
    t0 = time.perf_counter()
    org = np.ascontiguousarray(org, dtype=np.float64).reshape(-1, 3)
    dirs = np.ascontiguousarray(dirs, dtype=np.float64).reshape(-1, 3)
    dirs = dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
    n = len(org)
    if ctx is None:
        ctx = Context(scene)
        ctx.rr_depth = settings.rr_depth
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
            est = trace_rays(ctx, org[si], dirs[si], keys, settings, tmax=tm, cache=irr_cache)
            acc[idx] = est.reshape(len(idx), per_pass, 3).mean(axis=1)
        sums += acc
        sq += acc**2
    mean = sums / npass
    var = np.maximum(sq / npass - mean**2, 0)
    return RadianceResult(rgb=mean, rgb_stderr=np.sqrt(var / max(npass - 1, 1)),
                          samples=np.full(n, npass * per_pass), seconds=time.perf_counter() - t0,
                          settings=settings.as_dict())


#: camera rays that probe the surfaces for the records of an image's cache (at most)
IMAGE_PROBES = 20000


def image_cache(scene, org, dirs, progress=None, **kw):
    """An irradiance cache (``daylum.trace.cache``) for camera rays org, dirs (n, 3): records
    where (up to IMAGE_PROBES evenly spread) rays first meet a plain diffuse surface. None
    when the settings leave it out (``cache`` off, direct only) or nothing diffuse is seen."""
    from daylum.trace import cache

    settings = make_settings(**kw)
    if not use_cache(settings):
        return None
    every = max(1, len(org) // IMAGE_PROBES)
    rows = np.column_stack([org, dirs])[::every]
    runner = _Runner(scene, settings)
    try:
        return cache.build(runner, np.ascontiguousarray(rows, float), settings,
                           getattr(runner, "nworkers", settings.nworkers), rays=True,
                           progress=progress)
    finally:
        runner.close()
