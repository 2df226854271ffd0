"""The stages that build an irradiance cache (``daylum.trace.cache``) for a grid or a picture.

Records are placed where the sensors (or a picture's camera rays) look: probe rays give
surface points, kept one per cell of a (position, normal) grid; each record gets the
harmonic mean distance R of the surfaces around it. Where records of one level leave probe
points uncovered (corners, small features) a finer level is added. Then every record's E_rest
is traced by passes, to its own target error, and the grid's sensors (or the picture's rays)
end their paths at the records: the cache travels to the tracer as an argument of their job
(``SensorPaths.cache``, ``image.RayPaths.cache``).

Each stage is a job of the runner protocol (``daylum.drivers.runner``): ``Probe``,
``ProbeRays``, ``Radius``, then ``SensorPaths(rest_only=True)`` for the records.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from daylum.core.rng import Dim, lane_keys, uniform
from daylum.core.sampling import cosine_hemisphere, dot
from daylum.drivers.passes import SensorPaths, chunks, passes
from daylum.geometry.hits import offset_origins
from daylum.trace.cache import IrradianceCache, cacheable

#: grids with at least this many sensors use the cache when ``cache`` is "auto"
AUTO_SENSORS = 2000
#: probe rays per sensor (record placement; more for small grids, so that there are at
#: least PROBE_TOTAL probe points) and rays per record for its radius
PROBES = 4
PROBE_TOTAL = 4000
PROBE_MAX = 256
RADIUS_RAYS = 32
#: cell size of the first record level, as a fraction of the median probe distance
CELL = 0.15
#: finer levels (cell halved each) for points the coarser levels leave uncovered
LEVELS = 3
#: records' own accuracy: relative standard error target and path limits
RECORD_ERROR = 0.05
RECORD_SAMPLES = 128
RECORD_MAX = 512
_SEED_PROBE = 0x5EED_0001
_SEED_RADIUS = 0x5EED_0002
SEED_RECORD = 0x5EED_0003


def _cosine_rays(ctx, rows, idx, seed, count):
    """``count`` cosine-distributed rays from each of the points rows (x y z nx ny nz, row k
    is row idx[k] of the whole set), keyed by (seed, row, ray): their directions
    (len(idx)*count, 3) and first hits."""

    si = np.repeat(idx, count)
    keys = lane_keys(seed, si, np.zeros_like(si), np.tile(np.arange(count), len(idx)))
    at = np.repeat(np.arange(len(idx)), count)
    P = rows[at, :3]
    N = rows[at, 3:6]
    d, _ = cosine_hemisphere(N, uniform(keys, Dim.CACHE_PROBE, 0, 0),
                            uniform(keys, Dim.CACHE_PROBE, 0, 1))
    geom = ctx.geom
    return d, geom.intersect(offset_origins(P, N, geom.eps_at(P), d), d)


def _diffuse_hits(ctx, d, h) -> np.ndarray:
    """The hits h of rays along d that land on a cacheable surface, as points (k, 7):
    x y z, nx ny nz facing the ray's origin, and the distance."""
    ok = h.hit
    ok[ok] = cacheable(ctx.mats, ctx.mats.surf_mat[h.surf[ok]])
    Nf = h.N[ok] * np.where(dot(d[ok], h.N[ok]) < 0, 1.0, -1.0)[:, None]
    return np.column_stack([h.P[ok], Nf, h.t[ok]])


@dataclass(frozen=True)
class Probe:
    """Job: diffuse surface points (k, 7) seen from sensors by ``count`` rays each (see
    ``_diffuse_hits``)."""

    seed: int
    count: int = PROBES

    def __call__(self, worker, rows, idx, _arg) -> np.ndarray:
        ctx = worker.context()
        return _diffuse_hits(ctx, *_cosine_rays(ctx, rows, idx, self.seed ^ _SEED_PROBE,
                                                self.count))


@dataclass(frozen=True)
class ProbeRays:
    """Job: diffuse surface points (k, 7) first hit by rays (origin, unit direction)."""

    def __call__(self, worker, rows, idx, _arg) -> np.ndarray:
        ctx = worker.context()
        d = rows[:, 3:6]
        return _diffuse_hits(ctx, d, ctx.geom.intersect(rows[:, :3], d))


@dataclass(frozen=True)
class Radius:
    """Job: harmonic mean distance (len(idx),) from record points to the surfaces around
    them (inf if every ray escapes)."""

    seed: int

    def __call__(self, worker, rows, idx, _arg) -> np.ndarray:
        n = len(idx)
        _, h = _cosine_rays(worker.context(), rows, idx, self.seed ^ _SEED_RADIUS,
                            RADIUS_RAYS)
        inv = np.where(h.hit, 1.0 / np.maximum(h.t, 1e-12), 0.0).reshape(n, RADIUS_RAYS)
        s = inv.sum(axis=1)
        with np.errstate(divide="ignore"):
            return np.where(s > 0, RADIUS_RAYS / s, np.inf)


def select(points: np.ndarray, cell: float) -> np.ndarray:
    """Indices of points (k, 6+) kept one per cell of size ``cell`` and normal octant-ish bin
    (the first point of each cell in input order: deterministic)."""
    if len(points) == 0:
        return np.zeros(0, int)
    c = np.floor(points[:, :3] / cell).astype(np.int64)
    nb = np.round(points[:, 3:6] * 2).astype(np.int64)  # 5 bins per normal component
    key = np.column_stack([c, nb])
    _, first = np.unique(key, axis=0, return_index=True)
    return np.sort(first)


def _run_rows(runner, job, rows, settings):
    """One result per chunk of rows, for a probe or radius job."""
    tasks = [(c, None) for c in chunks(np.arange(len(rows)), 1, settings, runner.nworkers)]
    return list(runner.map(job, rows, tasks))


def _place(runner, pts, settings):
    """Record points (r, 6) and radii (r,) over the probe points pts (k, 7), level by level."""
    cell = CELL * float(np.median(pts[:, 6]))
    rec_rows = np.zeros((0, 6))
    rec_R = np.zeros(0)
    todo = pts[:, :6]
    a = settings.cache_accuracy
    for level in range(LEVELS):
        if len(todo) == 0:
            break
        new = todo[select(todo, cell / 2**level)]
        R = np.concatenate(_run_rows(runner, Radius(settings.seed), new, settings))
        # a record reaches at least half its cell (else the tiny ones in corners never
        # serve) and at most eight first-level cells (open surroundings give R = inf)
        R = np.clip(R, 0.5 * cell / 2**level / a, 8 * cell / a)
        rec_rows = np.vstack([rec_rows, new])
        rec_R = np.concatenate([rec_R, R])
        placed = IrradianceCache(rec_rows[:, :3], rec_rows[:, 3:6], rec_R, accuracy=a)
        _, _, ok = placed.weights(todo[:, :3], todo[:, 3:6])
        todo = todo[~ok]
    return rec_rows, rec_R


def build(runner, rows: np.ndarray, settings, rays: bool = False,
          progress=None) -> IrradianceCache | None:
    """The records for these sensors (n, 6) (or, with ``rays``, camera rays: origin and unit
    direction), placed and traced through ``runner``. ``progress(done, total)`` follows the
    records' passes. None when nothing diffuse is seen."""
    if rays:
        found = _run_rows(runner, ProbeRays(), rows, settings)
    else:
        count = int(np.clip(-(-PROBE_TOTAL // len(rows)), PROBES, PROBE_MAX))
        found = _run_rows(runner, Probe(settings.seed, count), rows, settings)
    pts = np.concatenate(found) if found else np.zeros((0, 7))
    if len(pts) == 0:
        return None
    rec_rows, rec_R = _place(runner, pts, settings)
    # E_rest of every record, to its own target error
    rs = replace(settings, target_error=RECORD_ERROR, samples=RECORD_SAMPLES,
                 max_samples=RECORD_MAX, seed=settings.seed ^ SEED_RECORD)
    res = passes(runner, rec_rows, SensorPaths(rs, rest_only=True), progress)
    return IrradianceCache(rec_rows[:, :3], rec_rows[:, 3:6], rec_R, res.mean, res.var_mean,
                           res.var_lux_mean, settings.cache_accuracy)


def prepare() -> None:
    """Import the k-d tree that placing records uses, before a runner starts its workers:
    a Ctrl-C that landed inside that import (in the parent, while the pool ran) made Python
    exit by the signal instead of with status 130."""
    import scipy.spatial  # noqa: F401


def use_cache(settings, nsensors: int | None = None) -> bool:
    """Whether a grid of nsensors sensors (None: a picture) uses the irradiance cache: never
    without interreflection or with ``cache`` "off"; "auto" means on for pictures and for
    grids of ``AUTO_SENSORS`` sensors or more."""
    if settings.direct_only or settings.bounces < 1 or settings.cache == "off":
        return False
    if settings.cache == "on" or nsensors is None:
        return True
    return nsensors >= AUTO_SENSORS
