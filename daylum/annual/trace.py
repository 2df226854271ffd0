"""Hourly illuminance over a year: daylight coefficients for the sky, the sun exactly.

For each sensor the path tracer runs once under the basis sky (``daylum.trace.basis``):
paths give the sensor's coefficients per sky bin, split into direct and indirect. Hour h
then has

    E(h) = 179 (C_direct + C_indirect) . sky(h)             every bin's mean radiance
         + E_sun(h) T(h) cos(h)                             the sun's disc, one shadow ray
         + C_indirect pooled over the sun's coarse bin . sun  the sun's interreflected light

with sky(h) and E_sun(h) (the disc's direct-normal illuminance) from gendaylit's Perez sky
of the hour (``daylum.annual.sky``). The sun's direct light is never binned: one shadow ray
per sensor and sun-up hour, through glass at its own angle, gives T(h) cos(h). The indirect
sun uses coefficients pooled over a coarser bin (MF ``sun_mf``, default 1: the 145 Tregenza
patches), where many more paths land than in one fine bin.

Errors: the passes of each sensor are dealt into ``GROUPS`` groups; the spread of the
groups' hourly illuminance is the standard error of each hour (the direct sun carries
none). Sensors are traced in blocks of ``BLOCK``: the coefficients of one block only are
held, so memory grows with the hourly output, not with sensors x bins.

Blinds (``shade``): a second scene with the blinds drawn gets its own coefficients and sun
rays; as IES LM-83, an hour uses it when more than ``shade_fraction`` of the sensors receive
more than ``shade_lux`` of direct sun in the open scene. ``direct_sun`` is always the open
scene's (LM-83's ASE quantity: the sun's disc alone, no interreflection, no blinds).
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field, replace

import numpy as np

from daylum.annual.sky import hourly_skies
from daylum.drivers.coefficients import Coefficients
from daylum.drivers.passes import CHUNK_LANES, chunks
from daylum.drivers.runner import LocalRunner
from daylum.errors import SceneError, UsageError
from daylum.scene import material_of
from daylum.trace.basis import SkyBins, Stage, scene_sky, with_basis_sky
from daylum.trace.integrator import Context
from daylum.trace.settings import make_settings

GROUPS = 4  # pass groups for the hourly standard errors
BLOCK = 2048  # sensors traced and turned into hours together
WHITE = 179.0
#: default paths per sensor (the tracer's default) and paths per pass
SAMPLES = 1024


@dataclass
class AnnualTrace:
    """Hourly results: illuminance, its stderr and direct_sun (h, n) float32 lux; shaded (h,)
    bool hours with blinds; samples (n,) paths per sensor; warnings; seconds; settings."""

    illuminance: np.ndarray
    stderr: np.ndarray
    direct_sun: np.ndarray
    shaded: np.ndarray
    samples: np.ndarray
    seconds: float
    settings: dict
    warnings: list = field(default_factory=list)


def prepare(scene, ignore_scene_sky: bool = False, what: str = "scene"):
    """The scene with the basis sky, and warnings. A scene with its own sky or sun (a
    ``source`` that emits) is an error, or loses them with a warning (ignore_scene_sky)."""

    warns = []
    sky = scene_sky(scene)
    if sky:
        p = sky[0].prim
        if not ignore_scene_sky:
            raise SceneError(f"the {what} has its own sky or sun ('{p.id}'): daylum annual makes "
                             "the sky of every hour from the weather file; remove it, or give "
                             "--ignore-scene-sky", p.file, p.line)
        names = ", ".join(f"'{s.prim.id}'" for s in sky)
        warns.append(f"{p.file}:{p.line}: the {what}'s own sky and sun ({names}) are ignored")

    def kind(s):
        m = material_of(s.modifier)
        return m.type if m is not None else None

    lamps = [s for s in scene.surfaces if s.prim.type != "source"
             and kind(s) in ("light", "spotlight", "glow")]
    if lamps:
        p = lamps[0].prim
        warns.append(f"{p.file}:{p.line}: light sources ('{p.id}', {len(lamps)} surfaces) are "
                     "left out: annual results are daylight only")
    illums = [s for s in scene.surfaces if kind(s) == "illum"]
    if illums:
        p = illums[0].prim
        warns.append(f"{p.file}:{p.line}: illum surfaces ('{p.id}', {len(illums)}) hold the "
                     "light of one sky: they are left out as sources, and light does not pass "
                     "them; use the scene without mkillum's output")
    return with_basis_sky(scene), warns


class _Coefficients:
    """Sums of pass coefficients per sensor of a block, dealt into GROUPS groups."""

    def __init__(self, n, nb):
        self.g = np.zeros((GROUPS, n, 2, nb), np.float32)
        self.cnt = np.zeros((GROUPS, n), np.int64)
        self.y = np.zeros(n)   # per-pass check value sums (annual sky-total lux)
        self.y2 = np.zeros(n)
        self.nb = np.zeros(n, np.int64)

    def add(self, idx, passes, r, batch, probe):
        m = r / batch  # (k, npass, 2, nb) pass means
        for j, p in enumerate(passes):
            self.g[p % GROUPS, idx] += m[:, j]
            self.cnt[p % GROUPS, idx] += 1
        y = m.sum(axis=2) @ probe  # (k, npass)
        self.y[idx] += y.sum(axis=1)
        self.y2[idx] += (y**2).sum(axis=1)
        self.nb[idx] += len(passes)

    def rel_error(self, rows):
        nb = self.nb[rows]
        mean = self.y[rows] / nb
        var = np.maximum(self.y2[rows] / nb - mean**2, 0) / np.maximum(nb - 1, 1)
        return np.where(mean > 0, np.sqrt(var) / np.where(mean > 0, mean, 1), 0.0)

    def means(self):
        """Group means (GROUPS, n, 2, nb)."""
        return self.g / np.maximum(self.cnt, 1)[:, :, None, None]


def _trace_block(runner, rows, settings, st, probe, progress, t0):
    """Passes over rows (k, 6) of the basis stage st until each sensor's annual check value
    reaches the target error (see ``daylum.drivers.passes``); returns the block's
    _Coefficients."""

    n = len(rows)
    job = Coefficients(settings, st)
    acc = _Coefficients(n, st.bins.n + (st.sun_bins.n if st.sun_bins is not None else 0))
    first = -(-max(GROUPS, -(-settings.samples // settings.batch)) // GROUPS) * GROUPS
    cap = max(first, settings.max_samples // settings.batch)
    active = np.arange(n)
    npass, done = first, 0
    while len(active):
        passes = np.arange(done, done + npass)
        tasks = [(c, passes) for c in chunks(active, npass, settings, runner.nworkers)]
        for (idx, _), r in zip(tasks, runner.map(job, rows, tasks)):
            acc.add(idx, passes, r, settings.batch, probe)
            if progress is not None:
                progress(len(idx) * npass)
        done += npass
        if settings.target_error <= 0:
            break
        if settings.time_limit and time.perf_counter() - t0 > settings.time_limit:
            break
        need = (acc.rel_error(active) > settings.target_error) & (acc.nb[active] < cap)
        active = active[need]
        npass = min(done, cap - done)
        if npass <= 0:
            break
    return acc


def _sun_rays(run, rows, settings, st, dirs) -> np.ndarray:
    """Direct-sun factors (h, k) of sensors rows (k, 6) for sun directions dirs (h, 3)
    (``daylum.trace.basis.sun_transmittance``), run as tasks of the runner."""

    per = max(1, CHUNK_LANES // max(1, 9 * len(dirs)) * 16)
    per = max(1, min(per, -(-len(rows) // (2 * run.nworkers))))
    tasks = [(np.arange(a, min(len(rows), a + per)), np.zeros(1, np.int64))
             for a in range(0, len(rows), per)]
    parts = list(run.map(Coefficients(settings, replace(st, sun=dirs)), rows, tasks))
    return np.concatenate(parts, axis=1) if parts else np.zeros((len(dirs), 0), np.float32)


def _sky_hours(C, sky):
    """Hourly irradiance per unit (GROUPS, k, h) of group coefficients C (GROUPS, k, 2, nb)
    under the binned skies sky (h, nb): every coefficient, direct and indirect."""
    G, k, _, nb = C.shape
    tot = (C[:, :, 0] + C[:, :, 1]).reshape(G * k, nb)
    return (tot @ sky.T).reshape(G, k, len(sky))


class _Pool:
    """The coarse bins the sun's interreflected light is spread on; the tracer pools the
    indirect coefficients over them by each contribution's own direction."""

    def __init__(self, bins: SkyBins, sun_mf: int):
        self.coarse = SkyBins(sun_mf, bins.ground_mf)
        self.omega = self.coarse.omega


#: hourly arrays larger than this (bytes) are memory maps in ``out_dir`` when one is given
MEMMAP_BYTES = 1 << 30


def hourly_array(shape, out_dir=None) -> np.ndarray:
    """A zero float32 (hours, sensors) array: in memory, or a memory-mapped .npy file in
    out_dir when larger than MEMMAP_BYTES (a 10^5-sensor year is 3.5 GB a matrix)."""
    if out_dir is None or 4 * shape[0] * shape[1] <= MEMMAP_BYTES:
        return np.zeros(shape, np.float32)
    import tempfile

    fd, name = tempfile.mkstemp(suffix=".npy", dir=out_dir)
    os.close(fd)
    return np.lib.format.open_memmap(name, mode="w+", dtype=np.float32, shape=shape)


def _checked_sensors(sensors) -> np.ndarray:
    """Sensors (n, 6) as float64 with unit directions; a UsageError for none, non-finite
    numbers or a zero direction."""
    sensors = np.array(sensors, dtype=np.float64).reshape(-1, 6)
    if len(sensors) == 0:
        raise UsageError("the sensor grid has no sensor")
    norm = np.linalg.norm(sensors[:, 3:6], axis=1)
    if not (np.all(np.isfinite(sensors)) and np.all(norm > 0)):
        raise UsageError("sensors must be finite numbers with non-zero directions")
    sensors[:, 3:6] /= norm[:, None]
    return sensors


def _direct_sun(run, sensors, settings, stage, skies, sunny, out_dir) -> np.ndarray:
    """(H, n) lux of the sun's disc at every sensor and hour (0 where the sun is down), by
    shadow rays in blocks of sensors (the runner is closed at once on an error)."""
    H, n = len(skies.up), len(sensors)
    sun_lux = skies.sun_lux[sunny, None].astype(np.float32)
    direct = hourly_array((H, n), out_dir)
    try:
        for a in range(0, n, BLOCK):
            rows = sensors[a:a + BLOCK]
            direct[sunny, a:a + BLOCK] = _sun_rays(run, rows, settings, stage,
                                                   skies.sun_dir[sunny]) * sun_lux
    except BaseException:
        run.close(False)
        raise
    return direct


def _hours_of_block(C, bins, sky, sun_col, sun_w) -> np.ndarray:
    """(G, k, hours) lux of a block's coefficients C (G, k, 2, bins + coarse bins) under the
    hours' skies (hours, bins), with the sun's interreflected light through the pooled
    indirect coefficients (its coarse bin sun_col and weight sun_w per hour)."""
    E = _sky_hours(C[..., :bins.n], sky)
    Ip = C[:, :, 1, bins.n:]  # (G, k, ncoarse)
    E += Ip[:, :, sun_col] * sun_w[None, None, :]
    E *= WHITE
    return E


@dataclass
class _Year:
    """What every scene's trace of the year shares: the sensors, settings and stage, the
    hours' skies and sun, and the arrays the results go into."""

    sensors: np.ndarray
    settings: object
    stage: Stage
    probe: np.ndarray
    skies: object
    bins: SkyBins
    on: np.ndarray        # hours with the sun up
    sunny: np.ndarray     # hours with direct sun
    sun_col: np.ndarray   # coarse bin of the sun, per hour of ``on``
    sun_w: np.ndarray     # its weight, per hour of ``on``
    direct: np.ndarray    # (H, n) the open scene's direct sun
    illum: np.ndarray     # (H, n) results
    err: np.ndarray
    samples: np.ndarray   # (n,) paths per sensor
    step: object          # progress(paths done)
    t0: float


def _trace_scene(y: _Year, run, hours: np.ndarray, own_sun: bool) -> bool:
    """Trace one scene (open, or with the shades) for its hours, block by block of sensors,
    into y.illum and y.err; own_sun: the sun's disc by this scene's own rays (else the open
    scene's direct sun). Closes the runner. True if every coefficient was zero."""
    use = np.intersect1d(y.on, hours)
    pos = np.searchsorted(y.on, use)
    lit = np.intersect1d(y.sunny, use)
    sky = y.skies.sky[use]
    zero = True
    ok = False
    try:
        for a in range(0, len(y.sensors), BLOCK):
            rows = y.sensors[a:a + BLOCK]
            acc = _trace_block(run, rows, y.settings, y.stage, y.probe, y.step, y.t0)
            y.samples[a:a + BLOCK] = np.maximum(y.samples[a:a + BLOCK],
                                                acc.nb * y.settings.batch)
            C = acc.means()  # (G, k, 2, nb + ncoarse)
            if np.any(C):
                zero = False
            if len(use) == 0:
                continue
            E = _hours_of_block(C, y.bins, sky, y.sun_col[pos], y.sun_w[pos])
            mean = E.mean(axis=0).T  # (len(use), k)
            # the sun's disc: the open scene's direct sun, or this scene's own rays
            if own_sun:
                sun_part = _sun_rays(run, rows, y.settings, y.stage, y.skies.sun_dir[lit]) * \
                    y.skies.sun_lux[lit, None].astype(np.float32)
            else:
                sun_part = y.direct[lit, a:a + BLOCK]
            mean[np.searchsorted(use, lit)] += sun_part
            y.illum[use, a:a + BLOCK] = mean
            y.err[use, a:a + BLOCK] = (E.std(axis=0, ddof=1) / np.sqrt(GROUPS)).T
        ok = True
    finally:
        run.close(ok)
    return zero


def annual_trace(scene, sensors, weather, *, shade=None, ground_reflectance: float = 0.2,
                 sky_mf: int = 4, sun_mf: int = 1, shade_fraction: float = 0.02,
                 shade_lux: float = 1000.0, progress=None, runners=None, out_dir=None,
                 rule_sensors: int | None = None, **kw) -> AnnualTrace:
    """Hourly illuminance at sensors (n, 6) for every hour of an AnnualWeather.

    scene (and shade) : resolved scenes *with* the basis sky (see :func:`prepare`);
    progress(done, total) : optional; runners : optional list, per scene (the open one, then
    shade), of ``make(settings)`` returning the runner (``daylum.drivers.runner``) of the
    chunk tasks (e.g. a ``daylum.cluster.dask_runner`` factory bound to the scene as loaded:
    a cluster worker builds the basis sky itself); default this process or a local pool.
    out_dir : a folder for the hourly arrays as memory-mapped .npy files when they are large
    (``hourly_array``). rule_sensors : only the first this many sensors decide the blinds
    (default all). kw : tracer settings (samples, target_error, max_samples, time_limit,
    seed, workers, bounces).
    """

    t0 = time.perf_counter()
    sensors = _checked_sensors(sensors)
    if not 0 <= ground_reflectance <= 1:
        raise UsageError("--ground-reflectance is a fraction between 0 and 1")
    kw.setdefault("samples", SAMPLES)
    base = make_settings(**kw)
    batch = max(1, base.samples // (2 * GROUPS))
    bins = SkyBins(sky_mf)
    pool = _Pool(bins, sun_mf)
    settings = replace(base, cache="off", batch=batch)
    stage = Stage(bins, sun_bins=pool.coarse)
    skies = hourly_skies(weather, bins, ground_reflectance)
    H, n = len(skies.up), len(sensors)
    on = np.flatnonzero(skies.up)
    sunny = np.flatnonzero(skies.sun_lux > 0)
    sun_col = pool.coarse.index(skies.sun_dir[on]) if len(on) else np.zeros(0, int)
    sun_w = skies.sun_lux[on] / pool.omega[sun_col] / WHITE if len(on) else np.zeros(0)
    # check value of the target error: each pass's share of the year's total sky
    probe = np.zeros(bins.n + pool.coarse.n)
    probe[:bins.n] = skies.sky[on].sum(axis=0)
    scenes = [scene] + ([shade] if shade is not None else [])
    ctxs = [Context(s) for s in scenes]
    # direct sun: the sun rays of every sensor and sunny hour (the open scene's), as tasks
    run = runners[0](settings) if runners else LocalRunner(scenes[0], settings, ctxs[0])
    direct = _direct_sun(run, sensors, settings, stage, skies, sunny, out_dir)
    shaded = np.zeros(H, bool)
    if shade is not None:
        m = n if rule_sensors is None else rule_sensors
        for h in sunny:
            shaded[h] = np.count_nonzero(direct[h, :m] > shade_lux) > shade_fraction * m
    illum = hourly_array((H, n), out_dir)
    err = hourly_array((H, n), out_dir)
    samples = np.zeros(n, np.int64)
    first = -(-max(GROUPS, -(-settings.samples // batch)) // GROUPS) * GROUPS
    total = [n * first * len(scenes)]
    done = [0]

    def step(k):
        done[0] += k
        total[0] = max(total[0], done[0])
        if progress is not None:
            progress(done[0], total[0])

    year = _Year(sensors, settings, stage, probe, skies, bins, on, sunny, sun_col, sun_w,
                 direct, illum, err, samples, step, t0)
    zero = True
    for si, (sc, ctx) in enumerate(zip(scenes, ctxs)):
        if si > 0:
            run = runners[si](settings) if runners else LocalRunner(sc, settings, ctx)
        hours = np.flatnonzero(shaded) if si == 1 else np.flatnonzero(~shaded)
        zero &= _trace_scene(year, run, hours, own_sun=si > 0)
    warns = []
    if zero and not any(np.any(direct[h]) for h in sunny):
        warns.append("no daylight reaches any sensor: the scene has no opening to the sky "
                     "(every value is 0)")
    info = base.as_dict()
    info.update(batch=batch, cache="off", sky_mf=sky_mf, sun_mf=sun_mf, bins=bins.n,
                ground_reflectance=ground_reflectance, groups=GROUPS,
                shade_fraction=shade_fraction if shade is not None else None,
                shade_lux=shade_lux if shade is not None else None)
    return AnnualTrace(illum, err, direct, shaded, samples, time.perf_counter() - t0, info,
                       warns)
