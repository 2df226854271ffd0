"""The indirect-irradiance cache of sensor grids (Radiance's ambient cache, one level).

A dense grid of sensors looks at the same few surfaces over and over: tracing a whole path
for every look repeats the same interreflection many thousand times. With the cache a
sensor's path ends at its first purely diffuse hit x, where the light leaving x is

    L(x) = rho(x) / pi * (E_direct(x) + E_rest(x))

E_direct by next-event estimation at x with full weight (every light source, sun, sky and
portal once, no MIS share left to scattered rays) and E_rest, the irradiance at x from
everything else (interreflected light, and light no source sampling covers), interpolated
from records. A record is a point on a diffuse surface whose E_rest was traced with full
paths whose first segment does not count the sampled sources (pdf 0 in the MIS state): the
two parts add up to the whole irradiance with nothing counted twice.

Records are placed where the sensors look: probe rays from the sensors give surface points,
kept one per cell of a (position, normal) grid; each record gets the harmonic mean distance
R of the surfaces around it, and serves points x with Radiance's error measure
``|x - x_i| / R_i + sqrt(1 - n.n_i) < a`` (a = ``cache_accuracy``) that lie in its plane.
Where records of one level leave probe points uncovered (corners, small features) a finer
level is added. A hit that no record serves goes on as an ordinary path, so a missing record
costs time, never accuracy. The noise of the records is carried into each sensor's standard
error (the sensor's weight on every record it used, times that record's variance); the
interpolation itself is the approximation, as in Radiance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from daylum.materials import kinds
from daylum.trace.rng import lane_keys, uniform
from daylum.trace.sampling import cosine_hemisphere, dot

LUM = np.array([0.265, 0.670, 0.065])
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
#: nearest records looked at per query
K = 8
_SEED_PROBE = 0x5EED_0001
_SEED_RADIUS = 0x5EED_0002
SEED_RECORD = 0x5EED_0003


@dataclass(frozen=True)
class Stage:
    """What a grid worker task computes: ``probe`` (surface points seen by sensors),
    ``radius`` (records' harmonic mean distances), ``record`` (records' E_rest) or
    ``gather`` (sensors ending their paths at the cache)."""

    kind: str
    cache: IrradianceCache | None = None
    probes: int = PROBES


def cacheable(mats, m: np.ndarray) -> np.ndarray:
    """(n,) bool: materials m are plain Lambertian reflectors (no specular, no transmission)
    that reflect something (a black surface needs no records)."""
    return (mats.kind[m] == kinds.WARD) & (mats.spec[m] <= 0) & (mats.trans[m] <= 0) & \
        (mats.color[m] @ LUM > 0)


def _cosine_rays(ctx, rows, idx, seed, count):
    """``count`` cosine-distributed rays from each of the points rows[idx] (x y z nx ny nz),
    keyed by (seed, row, ray): their directions (len(idx)*count, 3) and first hits."""
    from daylum.geometry.hits import offset_origins

    si = np.repeat(idx, count)
    keys = lane_keys(seed, si, np.zeros_like(si), np.tile(np.arange(count), len(idx)))
    P = rows[si, :3]
    N = rows[si, 3:6]
    d, _ = cosine_hemisphere(N, uniform(keys, 1), uniform(keys, 2))
    geom = ctx.geom
    return d, geom.intersect(offset_origins(P, N, geom.eps_at(P), d), d)


def _diffuse_hits(ctx, d, h) -> np.ndarray:
    """The hits h of rays along d that land on a cacheable surface, as points (k, 7):
    x y z, nx ny nz facing the ray's origin, and the distance."""
    ok = h.hit
    ok[ok] = cacheable(ctx.mats, ctx.mats.surf_mat[h.surf[ok]])
    Nf = h.N[ok] * np.where(dot(d[ok], h.N[ok]) < 0, 1.0, -1.0)[:, None]
    return np.column_stack([h.P[ok], Nf, h.t[ok]])


def probe(ctx, rows: np.ndarray, idx: np.ndarray, seed: int, count: int = PROBES) -> np.ndarray:
    """Diffuse surface points (k, 7) seen from sensors rows[idx] by ``count`` rays each (see
    ``_diffuse_hits``)."""
    return _diffuse_hits(ctx, *_cosine_rays(ctx, rows, idx, seed ^ _SEED_PROBE, count))


def probe_rays(ctx, rows: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """Diffuse surface points (k, 7) first hit by rays rows[idx] (origin, unit direction)."""
    d = rows[idx, 3:6]
    return _diffuse_hits(ctx, d, ctx.geom.intersect(rows[idx, :3], d))


def radius(ctx, rows: np.ndarray, idx: np.ndarray, seed: int) -> np.ndarray:
    """Harmonic mean distance (len(idx),) from record points rows[idx] to the surfaces
    around them (inf if every ray escapes)."""
    n = len(idx)
    _, h = _cosine_rays(ctx, rows, idx, seed ^ _SEED_RADIUS, RADIUS_RAYS)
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


class IrradianceCache:
    """Records: points P (r, 3), facing normals N (r, 3), radius R (r,), E_rest (r, 3) W/m^2,
    its variance of the mean var (r, 3) and the variance of its lux var_lux (r,); without
    E (records placed, not yet traced) the values are zero."""

    def __init__(self, P, N, R, E=None, var=None, var_lux=None, accuracy=0.2):
        self.P = np.asarray(P, float)
        self.N = np.asarray(N, float)
        self.R = np.asarray(R, float)
        r = len(self.P)
        self.E = np.zeros((r, 3)) if E is None else np.asarray(E, float)
        self.var = np.zeros((r, 3)) if var is None else np.asarray(var, float)
        self.var_lux = np.zeros(r) if var_lux is None else np.asarray(var_lux, float)
        self.a = float(accuracy)
        self._tree = None

    def __len__(self) -> int:
        return len(self.P)

    def __getstate__(self):
        d = dict(self.__dict__)
        d["_tree"] = None  # rebuilt where it is used
        return d

    def _kd(self):
        if self._tree is None:
            from scipy.spatial import cKDTree

            self._tree = cKDTree(self.P)
        return self._tree

    def weights(self, x: np.ndarray, n: np.ndarray):
        """Records serving points x with facing normals n (q, 3): (rec (q, K) indices, w (q, K)
        normalized weights, 0 where unused; ok (q,) served by at least one record)."""
        q = len(x)
        if len(self) == 0 or q == 0:
            return np.zeros((q, K), int), np.zeros((q, K)), np.zeros(q, bool)
        k = min(K, len(self))
        rmax = self.a * np.max(self.R[np.isfinite(self.R)], initial=0.0)
        dist, rec = self._kd().query(x, k=k, distance_upper_bound=max(rmax, 1e-12))
        dist = dist.reshape(q, k)
        rec = rec.reshape(q, k)
        found = rec < len(self)
        r = np.where(found, rec, 0)
        Ri = self.R[r]
        ndot = np.einsum("qkj,qj->qk", self.N[r], n)
        dist = np.where(found, dist, 0.0)  # inf where no record was found
        err = dist / Ri + np.sqrt(np.maximum(0.0, 1.0 - ndot))
        # the record must lie in the point's plane (not on a nearby parallel surface)
        off = np.abs(np.einsum("qkj,qkj->qk", x[:, None, :] - self.P[r], self.N[r]))
        use = found & (ndot > 0) & (err < self.a) & (off <= 0.05 * self.a * Ri + 1e-9)
        w = np.where(use, (1.0 - err / self.a) ** 2, 0.0)
        tot = w.sum(axis=1)
        ok = tot > 0
        w = w / np.where(ok, tot, 1.0)[:, None]
        return r, w, ok

    def value(self, rec, w) -> np.ndarray:
        """Interpolated E_rest (q, 3) from weights()."""
        return np.einsum("qk,qkc->qc", w, self.E[rec])


def build(runner, sensors: np.ndarray, settings, nworkers, rays: bool = False,
          progress=None) -> IrradianceCache | None:
    """Place the records for these sensors (n, 6) (or, with ``rays``, camera rays: origin and
    unit direction) and trace them through ``runner``, whose tasks read ``runner.settings``.
    ``progress(done, total)`` follows the records' passes. Returns None when nothing diffuse
    is seen."""
    from dataclasses import replace

    from daylum.drivers.grid import _chunks, _passes

    def run_rows(stage, rows):
        """One task result per chunk of rows, for a probe or radius stage."""
        runner.settings = replace(settings, stage=stage)
        chunks = _chunks(np.arange(len(rows)), 1, settings, nworkers)
        return list(runner.run(rows, [(c, np.zeros(1, int)) for c in chunks]))

    try:
        if rays:
            found = run_rows(Stage("probe_rays"), sensors)
        else:
            count = int(np.clip(-(-PROBE_TOTAL // len(sensors)), PROBES, PROBE_MAX))
            found = run_rows(Stage("probe", probes=count), sensors)
        pts = np.concatenate(found) if found else np.zeros((0, 7))
        if len(pts) == 0:
            return None
        cell = CELL * float(np.median(pts[:, 6]))
        rec_rows = np.zeros((0, 6))
        rec_R = np.zeros(0)
        todo = pts[:, :6]
        a = settings.cache_accuracy
        for level in range(LEVELS):
            if len(todo) == 0:
                break
            new = todo[select(todo, cell / 2**level)]
            R = np.concatenate(run_rows(Stage("radius"), new))
            # a record reaches at least half its cell (else the tiny ones in corners never
            # serve) and at most eight first-level cells (open surroundings give R = inf)
            R = np.clip(R, 0.5 * cell / 2**level / a, 8 * cell / a)
            rec_rows = np.vstack([rec_rows, new])
            rec_R = np.concatenate([rec_R, R])
            placed = IrradianceCache(rec_rows[:, :3], rec_rows[:, 3:6], rec_R, accuracy=a)
            _, _, ok = placed.weights(todo[:, :3], todo[:, 3:6])
            todo = todo[~ok]
        # E_rest of every record, to its own target error
        rs = replace(settings, stage=Stage("record"), target_error=RECORD_ERROR,
                     samples=RECORD_SAMPLES, max_samples=RECORD_MAX,
                     seed=settings.seed ^ SEED_RECORD)
        runner.settings = rs
        res = _passes(runner, rec_rows, rs, nworkers, progress)
    finally:
        runner.settings = settings
    return IrradianceCache(rec_rows[:, :3], rec_rows[:, 3:6], rec_R, res.mean, res.var_mean,
                           res.var_lux_mean, a)
