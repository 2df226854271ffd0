"""Primary rays of a view: one origin and direction per pixel (or per jittered sample).

Image coordinates follow Radiance: x in [0, 1] left to right, y in [0, 1] bottom to top;
pixels are returned row by row from the top row, left to right (the picture's order).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from daylum.trace.view import View, ViewFrame


@dataclass(frozen=True)
class Rays:
    """Primary rays.

    org : (n, 3) float64 origins (on the fore clipping plane when -vo is set).
    dirs : (n, 3) float64 unit directions; zero where ``valid`` is False.
    tmax : (n,) float64 distance to the aft clipping plane along the ray (inf: none).
    valid : (n,) bool, False for image positions outside the view (fisheye corners).
    """

    org: np.ndarray
    dirs: np.ndarray
    tmax: np.ndarray
    valid: np.ndarray


def pixel_positions(
    width: int, height: int, jitter: tuple[np.ndarray, np.ndarray] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Image positions (x, y), each (height*width,) float64, of pixel centres (top row first).

    jitter : optional (dx, dy) offsets in pixels, each (height*width,) in [-0.5, 0.5).
    """
    row, col = np.divmod(np.arange(height * width), width)
    px = col + 0.5
    py = (height - 1 - row) + 0.5
    if jitter is not None:
        px = px + jitter[0]
        py = py + jitter[1]
    return px / width, py / height


def view_rays(view: View | ViewFrame, x: np.ndarray, y: np.ndarray) -> Rays:
    """Rays through image positions x, y ((n,) float64 in [0, 1]) of a view (Radiance viewray)."""
    f = view if isinstance(view, ViewFrame) else view.frame()
    v = f.view
    x = np.asarray(x, dtype=np.float64) + v.vs - 0.5
    y = np.asarray(y, dtype=np.float64) + v.vl - 0.5
    vdir, hvec, vvec = (np.asarray(a, dtype=np.float64) for a in (f.vdir, f.hvec, f.vvec))
    vp = np.asarray(v.vp, dtype=np.float64)
    n = x.size
    valid = np.ones(n, dtype=bool)
    aft = v.va > 1e-6
    span = v.va - v.vo
    t = v.type
    if t == "l":
        org = vp + v.vo * vdir + x[:, None] * hvec + y[:, None] * vvec
        dirs = np.broadcast_to(vdir, (n, 3)).copy()
        tmax = np.full(n, span if aft else np.inf)
        return Rays(org, dirs, tmax, valid)
    if t == "v":
        d = vdir + x[:, None] * hvec + y[:, None] * vvec
    elif t == "c":
        a = x * np.radians(v.vh)
        d = np.cos(a)[:, None] * vdir + np.sin(a)[:, None] * hvec + y[:, None] * vvec
    elif t == "h":
        z2 = 1.0 - x * x * f.hn2 - y * y * f.vn2
        valid = z2 >= 0.0
        z = np.sqrt(np.maximum(z2, 0.0))
        d = z[:, None] * vdir + x[:, None] * hvec + y[:, None] * vvec
    elif t == "a":
        x = x * (v.vh / 180.0)
        y = y * (v.vv / 180.0)
        r2 = x * x + y * y
        valid = r2 <= 1.0
        r = np.sqrt(np.minimum(r2, 1.0))
        z = np.cos(np.pi * r)
        s = np.where(
            r <= 1e-6, np.pi, np.sqrt(np.maximum(1.0 - z * z, 0.0)) / np.maximum(r, 1e-300)
        )
        d = z[:, None] * vdir + (x * s)[:, None] * hvec + (y * s)[:, None] * vvec
    else:  # planisphere
        x = x * np.sqrt(f.hn2)
        y = y * np.sqrt(f.vn2)
        r2 = x * x + y * y
        z = (1.0 - r2) / (1.0 + r2)
        d = z[:, None] * vdir + (x * (1 + z))[:, None] * hvec + (y * (1 + z))[:, None] * vvec
    org = vp + v.vo * d
    length = np.linalg.norm(d, axis=1)
    if t in "vc":
        tmax = span * length if aft else np.full(n, np.inf)
    else:
        tmax = np.full(n, span if aft else np.inf)
    dirs = np.where(valid[:, None], d / np.where(length > 0, length, 1.0)[:, None], 0.0)
    org = np.where(valid[:, None], org, vp)
    return Rays(org, dirs, tmax, valid)


def primary_rays(
    view: View,
    width: int,
    height: int,
    jitter: tuple[np.ndarray, np.ndarray] | None = None,
) -> Rays:
    """Rays for every pixel of a ``width`` x ``height`` image, top row first (n = w*h)."""
    x, y = pixel_positions(width, height, jitter)
    return view_rays(view.frame(), x, y)


# ---------------------------------------------------------------- rendering a view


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


def _supported(fn, options: dict) -> dict:
    """The subset of ``options`` that ``fn`` names as parameters (not merely **kwargs)."""
    import inspect

    try:
        params = inspect.signature(fn).parameters
    except (TypeError, ValueError):
        return {}
    named = {n for n, p in params.items() if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)}
    return {k: v for k, v in options.items() if k in named}


def _takes_tmax(radiance_fn) -> bool:
    """Whether the tracer's radiance() clips its first segment at a per-ray ``tmax`` (the
    public function forwards its keywords to ``daylum.drivers.grid.radiance``)."""
    if _supported(radiance_fn, {"tmax": 1}):
        return True
    try:
        from daylum.drivers.grid import radiance as grid_radiance
    except ImportError:
        return False
    return bool(_supported(grid_radiance, {"tmax": 1}))


def _tracer():
    from daylum.errors import DaylumError

    try:
        import daylum.trace as trace

        return trace.radiance, trace.irradiance
    except (ImportError, AttributeError) as err:
        raise DaylumError(
            f"the tracer (daylum.trace.radiance / irradiance) is not available: {err}"
        ) from None


def render(
    scene,
    view: View,
    width: int,
    height: int,
    *,
    irradiance: bool = False,
    aa: int = 2,
    progress: bool = False,
    **settings,
) -> Image:
    """Render ``view`` of ``scene`` at width x height pixels (see ``daylum image``).

    Every pixel is the mean of aa*aa jittered rays, each traced with ceil(samples / aa^2)
    paths by ``daylum.trace.radiance`` (or, with ``irradiance``, the irradiance on the
    surface each ray hits, facing the viewer, by ``daylum.trace.irradiance``).
    """
    import math
    import time

    radiance_fn, irradiance_fn = _tracer()
    t0 = time.perf_counter()
    k = aa * aa
    samples = int(settings.get("samples", 16))
    settings = dict(settings, samples=max(1, math.ceil(samples / k)))
    frame = view.frame()
    seed = int(settings.get("seed", 1))
    parts = [
        view_rays(frame, *pixel_positions(width, height, j))
        for j in jitter_offsets(width, height, aa, seed)
    ]
    org = np.concatenate([r.org for r in parts])
    dirs = np.concatenate([r.dirs for r in parts])
    tmax = np.concatenate([r.tmax for r in parts])
    valid = np.concatenate([r.valid for r in parts])
    npix = width * height
    rgb = np.zeros((org.shape[0], 3))
    var = np.zeros((org.shape[0], 3))
    if irradiance:
        extra = {"progress": _progress_callback("irradiance") if progress else None}
        rgb_v, se_v, n_v, ok = _irradiance_at_hits(
            scene, org[valid], dirs[valid], tmax[valid], irradiance_fn, settings, extra
        )
        idx = np.flatnonzero(valid)[ok]
    else:
        if np.isfinite(tmax[valid]).any() and not _takes_tmax(radiance_fn):
            # aft clipping: what lies beyond the aft plane renders black, as in rpict
            valid = valid & _within_aft(scene, org, dirs, tmax, valid)
            tmax = np.full_like(tmax, np.inf)
        # the irradiance cache of the interreflected light, shared by every chunk (forked
        # workers inherit it); see daylum.trace.cache
        _CACHE["irr"] = (_image_cache(scene, org[valid], dirs[valid], settings, progress)
                         if getattr(radiance_fn, "__module__", "") == "daylum.trace" else None)
        try:
            rgb_v, se_v, n_v = _radiance_chunks(
                scene, org[valid], dirs[valid], tmax[valid], settings, progress
            )
            idx = np.flatnonzero(valid)
            if float(settings.get("target_error") or 0) > 0:
                rgb_v, se_v, n_v = _refine(
                    scene, org, dirs, tmax, idx, rgb_v, se_v, n_v, k, npix, settings, t0
                )
        finally:
            records = len(_CACHE["irr"]) if _CACHE.get("irr") is not None else 0
            _CACHE.clear()
        settings = dict(settings, cache_records=records)
    nsamp = np.zeros(org.shape[0], dtype=np.int64)
    nsamp[idx] = n_v
    rgb[idx] = rgb_v
    var[idx] = np.asarray(se_v) ** 2
    rgb = rgb.reshape(k, npix, 3).mean(axis=0)
    se = np.sqrt(var.reshape(k, npix, 3).sum(axis=0)) / k
    centre = view_rays(frame, *pixel_positions(width, height)).valid
    return Image(
        rgb=rgb.reshape(height, width, 3).astype(np.float32),
        rgb_stderr=se.reshape(height, width, 3).astype(np.float32),
        valid=centre.reshape(height, width),
        samples=nsamp.reshape(k, npix).sum(axis=0).reshape(height, width),
        seconds=time.perf_counter() - t0,
        settings=settings,
    )


_LUMW = np.array([0.265, 0.670, 0.065])
_CACHE: dict = {}


def _image_cache(scene, org, dirs, settings, progress=False):
    """The irradiance cache for these camera rays, or None (``cache`` "off", direct only,
    a tracer without one); a progress bar on a terminal while its records are traced."""
    try:
        from daylum.drivers.grid import image_cache
    except ImportError:
        return None
    keys = ("bounces", "direct_only", "seed", "workers", "cache", "cache_accuracy")
    bar = []

    def update(done, total):  # the bar (and its thread) starts after the workers forked
        if not bar:
            bar.append(_progress_callback("irradiance cache"))
        if bar[0]:
            bar[0](done, total)

    try:
        return image_cache(scene, org, dirs, progress=update if progress else None,
                           **{k: settings[k] for k in keys if k in settings})
    finally:
        if bar and bar[0]:
            bar[0].stop()


def _refine(scene, org, dirs, tmax, idx, rgb_v, se_v, n_v, k, npix, settings, t0):
    """Further rounds for pixels whose luminance standard error exceeds ``target_error``
    (relative): their rays are traced again with as many paths as they already have (new
    random streams keyed by the round), until the target, ``max_samples`` paths per ray or
    ``time_limit`` is reached. Returns the combined (rgb, stderr, paths) of the rays idx."""
    import time

    target = float(settings["target_error"])
    per = int(settings["samples"])
    cap = int(settings.get("max_samples") or 16384)
    limit = float(settings.get("time_limit") or 0)
    seed = int(settings.get("seed", 1))
    pix = idx % npix
    n = np.asarray(n_v, dtype=np.float64).copy()
    rgb_v, var_v = rgb_v.copy(), se_v**2
    for rnd in range(1, 40):
        lum = np.bincount(pix, rgb_v @ _LUMW, npix) / k
        # pixel channel errors as reported, then luminance error as if channels correlate
        se_c = np.sqrt(np.stack([np.bincount(pix, var_v[:, c], npix) for c in range(3)], 1))
        need = (se_c @ _LUMW / k > target * np.abs(lum))[pix] & (n + n <= cap)
        if not need.any() or (limit and time.perf_counter() - t0 > limit):
            break
        sel = np.flatnonzero(need)
        add = max(per, int(n[sel].min()))
        more = dict(settings, samples=add, seed=chunk_seed(seed, 1_000_000 + rnd))
        ri = idx[sel]
        m2, se2, n2 = _radiance_chunks(scene, org[ri], dirs[ri], tmax[ri], more, False)
        add = n2[:, None].astype(np.float64)
        n1 = n[sel][:, None]
        rgb_v[sel] = (n1 * rgb_v[sel] + add * m2) / (n1 + add)
        var_v[sel] = (n1**2 * var_v[sel] + add**2 * se2**2) / (n1 + add) ** 2
        n[sel] += add[:, 0]
    return rgb_v, np.sqrt(var_v), n.astype(np.int64)


def _within_aft(scene, org, dirs, tmax, valid):
    """(n,) bool: rays whose first hit lies before their aft-plane distance ``tmax``."""
    import daylum.geometry

    out = np.zeros(len(org), dtype=bool)
    idx = np.flatnonzero(valid)
    hits = daylum.geometry.build(scene).intersect(org[idx], dirs[idx])
    out[idx] = np.asarray(hits.hit) & (np.asarray(hits.t) <= tmax[idx])
    return out


def _irradiance_at_hits(scene, org, dirs, tmax, irradiance_fn, settings, extra):
    """Irradiance (n_hit, 3) W/m^2 and its stderr at the first hits of rays, normals turned
    towards the viewer; also the (n,) bool mask of rays that hit something."""
    import daylum.geometry

    geom = daylum.geometry.build(scene)
    hits = geom.intersect(org, dirs, tmax=np.where(np.isfinite(tmax), tmax, np.inf))
    ok = np.asarray(hits.hit)
    n = np.asarray(hits.N)[ok]
    flip = np.einsum("ij,ij->i", n, dirs[ok]) > 0
    n = np.where(flip[:, None], -n, n)
    p = np.asarray(hits.P)[ok] + n * np.asarray(hits.eps)[ok][:, None]
    sensors = np.concatenate([p, n], axis=1)
    opts = dict(settings, **_supported(irradiance_fn, extra))
    res = irradiance_fn(scene, sensors, **opts)
    samples = np.asarray(getattr(res, "samples", np.full(len(sensors), settings["samples"])))
    return np.asarray(res.rgb), np.asarray(res.rgb_stderr), samples, ok


# ---------------------------------------------------------------- chunks over every core

CHUNK_RAYS = 16384  # fixed, so the random streams never depend on the number of workers
_WORKER: dict = {}


def chunk_seed(seed: int, chunk: int) -> int:
    """Seed of one chunk of rays: a function of the user's seed and the chunk number only."""
    state = np.random.SeedSequence([int(seed) & 0xFFFFFFFF, chunk, 0x1A6E]).generate_state(1)
    return int(state[0] & 0x7FFFFFFF)


def _context(scene, settings):
    """The tracer's per-scene context, built once per worker, if the tracer takes one."""
    try:
        import inspect

        from daylum.drivers.grid import radiance as grid_radiance
        from daylum.trace.integrator import Context
        from daylum.trace.settings import make_settings

        if "ctx" not in inspect.signature(grid_radiance).parameters:
            return None
        ctx = Context(scene)
        ctx.rr_depth = make_settings(**settings).rr_depth
        return ctx
    except Exception:  # noqa: BLE001 - without a context each chunk builds its own
        return None


def _init_worker(scene, settings, ctx=None):
    """A worker's scene and context: ``ctx`` if the parent built it before forking the
    pool, else built here."""
    _WORKER["scene"] = scene
    _WORKER["ctx"] = ctx if ctx is not None else _context(scene, settings)


def _trace_chunk(task):
    """Trace one chunk in a worker (or in this process): (rgb, stderr) each (m, 3)."""
    import daylum.trace as trace

    org, dirs, tmax, seed, settings = task
    kw = dict(settings, seed=seed, workers=1)
    if _WORKER.get("ctx") is not None:
        kw["ctx"] = _WORKER["ctx"]
    if np.isfinite(tmax).any():
        kw["tmax"] = tmax
    if _CACHE.get("irr") is not None:
        kw["irr_cache"] = _CACHE["irr"]
    res = trace.radiance(_WORKER["scene"], org, dirs, **kw)
    samples = getattr(res, "samples", None)
    samples = np.full(len(org), settings["samples"]) if samples is None else samples
    return np.asarray(res.rgb), np.asarray(res.rgb_stderr), np.asarray(samples)


def _progress_callback(what: str):
    """A rich progress bar on stderr as a callback progress(done, total); None if no rich."""
    try:
        from rich.progress import Progress
    except ImportError:
        return None
    bar = Progress(transient=True)
    task = bar.add_task(what, total=1)
    bar.start()

    def update(done, total):
        bar.update(task, completed=done, total=total)
        if done >= total:
            bar.stop()

    update.stop = bar.stop
    return update


def _radiance_chunks(scene, org, dirs, tmax, settings, progress: bool):
    """Radiance (n, 3), stderr (n, 3) and paths (n,) of rays, in fixed chunks over workers."""
    import os

    seed = int(settings.get("seed", 1))
    inner = {k: v for k, v in settings.items() if k not in ("seed", "workers")}
    n = org.shape[0]
    tasks = [
        (
            org[a : a + CHUNK_RAYS],
            dirs[a : a + CHUNK_RAYS],
            tmax[a : a + CHUNK_RAYS],
            chunk_seed(seed, i),
            inner,
        )
        for i, a in enumerate(range(0, n, CHUNK_RAYS))
    ]
    workers = int(settings.get("workers", 0)) or (os.cpu_count() or 1)
    workers = min(workers, len(tasks))
    out_rgb, out_se, out_n = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n, dtype=np.int64)
    pool = None
    if workers > 1:
        from daylum.drivers.pool import forks, start_pool

        # built once here: forked workers inherit it instead of each building its own
        ctx = _context(scene, inner) if forks() else None
        args = (scene, inner) if ctx is None else (scene, inner, ctx)
        pool = start_pool(workers, _init_worker, args)
        results = pool.imap(_trace_chunk, tasks)
    else:
        _init_worker(scene, inner)
        results = map(_trace_chunk, tasks)
    # the bar's refresh thread starts only after the workers have been forked
    update = _progress_callback("rendering") if progress else None
    ok = False
    try:
        for i, (rgb, se, ns) in enumerate(results):
            a = i * CHUNK_RAYS
            out_rgb[a : a + len(rgb)] = rgb
            out_se[a : a + len(rgb)] = se
            out_n[a : a + len(rgb)] = ns
            if update:
                update(min(n, a + len(rgb)), n)
        ok = True
    finally:
        if update:
            update.stop()
        from daylum.drivers.pool import stop_pool

        stop_pool(pool, ok)
        _WORKER.clear()
    return out_rgb, out_se, out_n
