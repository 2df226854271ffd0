"""Pictures: pixels -> jittered camera rays -> chunks of rays on a runner -> the picture.

Every pixel is the mean of aa*aa jittered rays (``daylum.drivers.rays``). The rays go in
fixed chunks of CHUNK_RAYS, seeded by (seed, chunk number), as tasks of one runner
(``daylum.drivers.runner``) that also runs the picture's irradiance-cache stages
(``daylum.drivers.cache``) and the refinement rounds, so the numbers never depend on the
number of workers. ``-i`` pictures are the irradiance at the surfaces the rays hit, a sensor
grid (``daylum.drivers.grid.irradiance``) on the same kind of runner.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

import daylum.geometry
from daylum.core.units import RGB_Y_WEIGHTS
from daylum.drivers import cache as stages
from daylum.drivers.grid import irradiance, trace_radiance
from daylum.drivers.rays import pixel_positions, view_rays
from daylum.drivers.runner import local_runner
from daylum.trace.cache import IrradianceCache
from daylum.trace.settings import Settings, make_settings
from daylum.trace.view import View

CHUNK_RAYS = 16384  # fixed, so the random streams never depend on the number of workers
#: camera rays that probe the surfaces for the records of a picture's cache (at most)
IMAGE_PROBES = 20000
#: settings the picture's cache takes from the picture's (the rest are the defaults)
CACHE_KEYS = ("bounces", "direct_only", "seed", "workers", "cache", "cache_accuracy")


@dataclass(frozen=True)
class Image:
    """A rendered picture.

    rgb : (h, w, 3) float32 radiance W/sr/m^2 (irradiance W/m^2 for -i), top row first.
    rgb_stderr : (h, w, 3) float32 standard error of each pixel value.
    valid : (h, w) bool, False outside the view (fisheye corners; those pixels are 0).
    samples : (h, w) int, paths traced for the pixel (over all its rays).
    seconds : wall time of the tracing.
    settings : the tracer settings used (per ray: samples are per jittered ray).
    """

    rgb: np.ndarray
    rgb_stderr: np.ndarray
    valid: np.ndarray
    samples: np.ndarray
    seconds: float
    settings: dict


def jitter_offsets(width: int, height: int, aa: int, seed: int) -> list[tuple[np.ndarray, ...]]:
    """Stratified sub-pixel offsets: aa*aa pairs (dx, dy), each (h*w,) in [-0.5, 0.5).

    Stratum (i, j) of an aa x aa grid over the pixel gets one uniform point; aa = 1 gives the
    pixel centre. The numbers depend only on the seed and the image size.
    """
    if aa == 1:
        zero = np.zeros(width * height)
        return [(zero, zero)]
    rng = np.random.default_rng([seed, width, height, 0x1A6E])
    out = []
    for j in range(aa):
        for i in range(aa):
            u = rng.random((2, width * height))
            out.append(((i + u[0]) / aa - 0.5, (j + u[1]) / aa - 0.5))
    return out



def chunk_seed(seed: int, chunk: int) -> int:
    """Seed of one chunk of rays: a function of the user's seed and the chunk number only."""
    state = np.random.SeedSequence([int(seed) & 0xFFFFFFFF, chunk, 0x1A6E]).generate_state(1)
    return int(state[0] & 0x7FFFFFFF)


@dataclass(frozen=True)
class RayPaths:
    """The job of a chunk of camera rays: rows (m, 7) origin, direction, aft distance; the
    task's value is the chunk number, whose random streams are keyed by
    ``chunk_seed(seed, chunk)``. Returns radiance (m, 3), its stderr (m, 3) and paths (m,).
    cache : the picture's IrradianceCache (paths end at their first plain diffuse hit)."""

    settings: Settings
    seed: int
    cache: IrradianceCache | None = None

    def __call__(self, worker, rows, idx, chunk):

        st = replace(self.settings, seed=chunk_seed(self.seed, chunk))
        org = np.ascontiguousarray(rows[:, :3])
        dirs = np.ascontiguousarray(rows[:, 3:6])
        dirs = dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
        tmax = rows[:, 6]
        res = trace_radiance(worker.context(), org, dirs, st,
                             tmax=tmax if np.isfinite(tmax).any() else None, cache=self.cache)
        return res.rgb, res.rgb_stderr, res.samples


def render(scene, view: View, width: int, height: int, *, irradiance: bool = False,
           aa: int = 2, progress: bool = False, runner=None, **settings) -> Image:
    """Render ``view`` of ``scene`` at width x height pixels (see ``daylum image``).

    Every pixel is the mean of aa*aa jittered rays, each traced with ceil(samples / aa^2)
    paths (or, with ``irradiance``, the irradiance on the surface each ray hits, facing the
    viewer). ``runner(scene, settings, ctx)``: the runner factory (default local).
    """
    t0 = time.perf_counter()
    k = aa * aa
    samples = int(settings.get("samples", 16))
    settings = dict(settings, samples=max(1, math.ceil(samples / k)))
    frame = view.frame()
    seed = int(settings.get("seed", 1))
    parts = [view_rays(frame, *pixel_positions(width, height, j))
             for j in jitter_offsets(width, height, aa, seed)]
    org, dirs, tmax, valid = (np.concatenate([getattr(r, a) for r in parts])
                              for a in ("org", "dirs", "tmax", "valid"))
    npix = width * height
    if irradiance:
        rgb_v, se_v, n_v, ok = _irradiance_at_hits(scene, org[valid], dirs[valid],
                                                   tmax[valid], settings, progress, runner)
        idx = np.flatnonzero(valid)[ok]
    else:
        idx = np.flatnonzero(valid)
        rgb_v, se_v, n_v, records = _radiance_picture(scene, org, dirs, tmax, idx, k, npix,
                                                      settings, progress, runner, t0)
        settings = dict(settings, cache_records=records)
    nsamp = np.zeros(org.shape[0], dtype=np.int64)
    rgb = np.zeros((org.shape[0], 3))
    var = np.zeros((org.shape[0], 3))
    nsamp[idx] = n_v
    rgb[idx] = rgb_v
    var[idx] = np.asarray(se_v) ** 2
    rgb = rgb.reshape(k, npix, 3).mean(axis=0)
    se = np.sqrt(var.reshape(k, npix, 3).sum(axis=0)) / k
    centre = view_rays(frame, *pixel_positions(width, height)).valid
    return Image(rgb=rgb.reshape(height, width, 3).astype(np.float32),
                 rgb_stderr=se.reshape(height, width, 3).astype(np.float32),
                 valid=centre.reshape(height, width),
                 samples=nsamp.reshape(k, npix).sum(axis=0).reshape(height, width),
                 seconds=time.perf_counter() - t0, settings=settings)


def _radiance_picture(scene, org, dirs, tmax, idx, k, npix, settings, progress, runner, t0):
    """Radiance, stderr and paths of the rays idx, and the cache's record count: the cache
    stages, the chunks and the refinement rounds, all on one runner."""
    if stages.use_cache(make_settings(**settings)):
        stages.prepare()
    run = (runner or local_runner)(scene, make_settings(**settings))
    ok = False
    try:
        # the irradiance cache of the interreflected light, shared by every chunk
        cache = _image_cache(run, org[idx], dirs[idx], settings, progress)
        job = RayPaths(make_settings(**settings), int(settings.get("seed", 1)), cache)
        rgb_v, se_v, n_v = _radiance_chunks(run, job, org[idx], dirs[idx], tmax[idx],
                                            progress)
        if float(settings.get("target_error") or 0) > 0:
            rgb_v, se_v, n_v = _refine(run, job, org, dirs, tmax, idx, (rgb_v, se_v, n_v),
                                       k, npix, settings, t0)
        ok = True
    finally:
        run.close(ok)
    return rgb_v, se_v, n_v, len(cache) if cache is not None else 0


def _image_cache(run, org, dirs, settings, progress=False):
    """The irradiance cache for these camera rays: records where (up to IMAGE_PROBES evenly
    spread) rays first meet a plain diffuse surface. None when the settings leave it out
    (``cache`` off, direct only) or nothing diffuse is seen; a progress bar on a terminal
    while its records are traced."""
    cs = make_settings(**{k: settings[k] for k in CACHE_KEYS if k in settings})
    if not stages.use_cache(cs):
        return None
    every = max(1, len(org) // IMAGE_PROBES)
    rows = np.ascontiguousarray(np.column_stack([org, dirs])[::every], float)
    bars: list = []
    cb: list = []

    def update(done, total):  # the bar (and its thread) starts after the workers forked
        if not cb:
            cb.append(_progress_callback("irradiance cache", bars))
        if cb[0]:
            cb[0](done, total)

    try:
        return stages.build(run, rows, cs, rays=True, progress=update if progress else None)
    finally:
        for b in bars:
            b.stop()


def _refine(run, job, org, dirs, tmax, idx, first, k, npix, settings, t0):
    """Further rounds for pixels whose luminance standard error exceeds ``target_error``
    (relative): their rays are traced again with as many paths as they already have (new
    random streams keyed by the round), until the target, ``max_samples`` paths per ray or
    ``time_limit`` is reached. ``first``: the (rgb, stderr, paths) of the rays idx so far;
    returns them combined with the new rounds'."""
    target = float(settings["target_error"])
    per = int(settings["samples"])
    cap = int(settings.get("max_samples") or 16384)
    limit = float(settings.get("time_limit") or 0)
    pix = idx % npix
    rgb_v, se_v, n_v = first
    n = np.asarray(n_v, dtype=np.float64).copy()
    rgb_v, var_v = rgb_v.copy(), se_v**2
    for rnd in range(1, 40):
        lum = np.bincount(pix, rgb_v @ RGB_Y_WEIGHTS, npix) / k
        # pixel channel errors as reported, then luminance error as if channels correlate
        se_c = np.sqrt(np.stack([np.bincount(pix, var_v[:, c], npix) for c in range(3)], 1))
        need = (se_c @ RGB_Y_WEIGHTS / k > target * np.abs(lum))[pix] & (n + n <= cap)
        if not need.any() or (limit and time.perf_counter() - t0 > limit):
            break
        sel = np.flatnonzero(need)
        add = max(per, int(n[sel].min()))
        more = replace(job, settings=make_settings(**dict(settings, samples=add)),
                       seed=chunk_seed(job.seed, 1_000_000 + rnd))
        ri = idx[sel]
        m2, se2, n2 = _radiance_chunks(run, more, org[ri], dirs[ri], tmax[ri], False)
        add = n2[:, None].astype(np.float64)
        n1 = n[sel][:, None]
        rgb_v[sel] = (n1 * rgb_v[sel] + add * m2) / (n1 + add)
        var_v[sel] = (n1**2 * var_v[sel] + add**2 * se2**2) / (n1 + add) ** 2
        n[sel] += add[:, 0]
    return rgb_v, np.sqrt(var_v), n.astype(np.int64)


def _irradiance_at_hits(scene, org, dirs, tmax, settings, progress, runner):
    """Irradiance (n_hit, 3) W/m^2 and its stderr at the first hits of rays, normals turned
    towards the viewer; also the (n,) bool mask of rays that hit something."""
    geom = daylum.geometry.build(scene)
    hits = geom.intersect(org, dirs, tmax=np.where(np.isfinite(tmax), tmax, np.inf))
    ok = np.asarray(hits.hit)
    n = np.asarray(hits.N)[ok]
    flip = np.einsum("ij,ij->i", n, dirs[ok]) > 0
    n = np.where(flip[:, None], -n, n)
    p = np.asarray(hits.P)[ok] + n * np.asarray(hits.eps)[ok][:, None]
    sensors = np.concatenate([p, n], axis=1)
    res = irradiance(scene, sensors, progress=_progress_callback("irradiance") if progress
                     else None, runner=runner, **settings)
    return np.asarray(res.rgb), np.asarray(res.rgb_stderr), np.asarray(res.samples), ok


def _progress_callback(what: str, bars: list | None = None):
    """A rich progress bar on stderr as a callback progress(done, total); None if no rich.
    ``bars`` gets the bar before it starts, for the caller to stop however the work ends
    (a Ctrl-C inside ``start`` included: a running bar holds stderr)."""
    try:
        from rich.progress import Progress
    except ImportError:
        return None
    bar = Progress(transient=True)
    if bars is not None:
        bars.append(bar)
    task = bar.add_task(what, total=1)
    bar.start()

    def update(done, total):
        bar.update(task, completed=done, total=total)
        if done >= total:
            bar.stop()

    update.stop = bar.stop
    return update


def _radiance_chunks(run, job: RayPaths, org, dirs, tmax, progress: bool):
    """Radiance (n, 3), stderr (n, 3) and paths (n,) of rays, in fixed chunks on ``run``."""
    n = org.shape[0]
    rows = np.column_stack([org, dirs, tmax])
    tasks = [(np.arange(a, min(n, a + CHUNK_RAYS)), i)
             for i, a in enumerate(range(0, n, CHUNK_RAYS))]
    out_rgb, out_se, out_n = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n, dtype=np.int64)
    bars: list = []
    try:
        update = _progress_callback("rendering", bars) if progress else None
        for (i, _), (rgb, se, ns) in zip(tasks, run.map(job, rows, tasks)):
            out_rgb[i] = rgb
            out_se[i] = se
            out_n[i] = ns
            if update:
                update(int(i[-1]) + 1, n)
    finally:
        for b in bars:
            b.stop()
    return out_rgb, out_se, out_n
