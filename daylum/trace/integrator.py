"""The wavefront path tracer: all live paths advance one segment per iteration.

One iteration: intersect every live ray; rays that escape pick up distant sources; rays that
hit are grouped by material family (one mask each) and each family shades its lanes: emitters
apply the light rules (``daylum.trace.emission``), see-through surfaces pass rays on, specular
materials reflect or refract, and the normal materials add next-event estimates and sample a
new direction; Russian roulette; survivors are compacted.

Per-lane state: ``lane`` (output row), ``o``/``d`` ray, ``beta`` throughput, ``pdf`` of the
last diffuse/glossy sampling (for MIS), ``delta`` (last event specular), ``prev`` (last
scattering point), ``full`` (all local sources were sampled there), ``depth`` (diffuse/glossy
events so far), ``seg`` (segments traced), ``key`` (random stream), ``primary`` (camera ray
not yet scattered), ``beta0`` (starting throughput, for roulette); camera rays also carry
``splits`` (times the path was split in two at glass, see ``daylum.materials.glass``).
"""

from __future__ import annotations

import numpy as np

from daylum.core import rows
from daylum.core.rng import Dim, r2, segment_keys, uniform
from daylum.core.sampling import cosine_hemisphere, dot
from daylum.core.units import RGB_Y_WEIGHTS as LUM
from daylum.geometry import build
from daylum.geometry.hits import offset_origins
from daylum.lights import build_lights
from daylum.materials import kinds
from daylum.materials.families import EMIT, LOBES, MIXTURE, PASS
from daylum.materials.resolve import choose as choose_mixtures
from daylum.materials.resolve import pattern_and_normal
from daylum.materials.table import compile_materials
from daylum.trace import antimatter
from daylum.trace.emission import distant_hits, emitter_hits
from daylum.trace.medium import advance
from daylum.trace.nee import nee
from daylum.trace.state import PathState, Shading, camera_paths, sensor_paths


class Context:
    """Everything built once per scene and worker: geometry, materials, lights."""

    def __init__(self, scene, geom=None):
        self.scene = scene
        self.geom = geom if geom is not None else build(scene)
        self.mats = compile_materials(self.geom, scene)
        self.lights = build_lights(scene, self.geom, self.mats)
        self.anti_sub = antimatter.subtract_matrix(self.mats)


def _sensor_eval(n):
    """evalf for a sensor: f = 1 (irradiance), cosine-weighted sampling pdf."""

    def evalf(wi, sel):
        c = np.maximum(dot(wi, n[sel]), 0.0)
        return np.repeat(c[:, None], 3, axis=1), c / np.pi

    return evalf


def trace_sensors(ctx: Context, P, N, keys, settings, qmc=None,
                  sensor_nee=True, rest_only=False, cache=None, log=None) -> np.ndarray:
    """One irradiance estimate (n, 3) W/m^2 per sensor lane (points P, unit normals N (n, 3)).

    qmc : optional (seq (n,), skey (n,)) sample number within its sensor and sensor key: the
    first direction and the sensor's light samples then follow a shifted R2 sequence.
    sensor_nee : False leaves out the light sampled at the sensor itself.
    rest_only : the first segment does not count sources that next-event estimation samples
    (the E_rest of a cache record, ``daylum.trace.cache``); cache : an IrradianceCache at
    which paths end at their first plain diffuse hit, log : list receiving (lane, record,
    lux weight) arrays of that use.
    """
    n = len(P)
    out = np.zeros((n, 3))
    geom = ctx.geom
    eps0 = geom.eps_at(P)
    vk = segment_keys(keys, 0)
    if qmc is not None:
        u1, u2 = r2(qmc[0], qmc[1], Dim.SENSOR_DIRECTION)
    else:
        u1 = uniform(vk, Dim.SENSOR_DIRECTION, 0, 0)
        u2 = uniform(vk, Dim.SENSOR_DIRECTION, 0, 1)
    evalf = _sensor_eval(N)
    if ctx.lights.diffusers is not None:
        d, cos, pd, w0, evalf = _towards_diffusers(ctx.lights.diffusers, P, N, u1, u2,
                                                   uniform(vk, Dim.SENSOR_DIFFUSER))
    else:
        d, cos = cosine_hemisphere(N, u1, u2)
        pd = np.full(n, 1 / np.pi)
        w0 = np.full(n, np.pi)
    # next-event estimate at the sensor itself (every source once)
    if sensor_nee:
        out += nee(ctx, P, N, eps0, vk, evalf, full=True, qmc=qmc)
        if getattr(ctx, "sky_basis", None) is not None:  # the sensor's own sky samples
            ctx.sky_basis.flush(np.arange(n), np.ones((n, 3)), direct=True)
    S = sensor_paths(P, N, d, w0, pd * cos, keys, offset_origins(P, N, eps0, d))
    if rest_only:  # pdf 0: a sampled source reached by the first ray gets MIS weight 0
        S.pdf = np.zeros(n)
    _run_cached(ctx, S, out, settings, cache, log)
    return out


#: share of a sensor's first directions sent towards diffusing windows (when there are any)
Q_DIFFUSER = 0.5


def _towards_diffusers(diff, P, N, u1, u2, u3):
    """First directions from sensors: cosine sampling mixed with sampling of diffusing windows.

    The light a diffusing (trans) window passes on has no source to sample, so with cosine
    sampling alone a sensor finds a small window only by chance. Mixing in solid-angle
    sampling of the window triangles (one-sample MIS with the mixture density) keeps the
    estimate unbiased while most of the window's light is found. Returns d, cos, pd (pd*cos is
    the solid-angle density), w0 = cos / density, and the sensor's evalf with that density.
    """
    to_win = u3 < Q_DIFFUSER
    d, _ = cosine_hemisphere(N, u1, u2)
    if np.any(to_win):
        d[to_win] = diff.sample(P[to_win], u1[to_win], u2[to_win])
    def density(wi, sel):
        """Cosine of wi at the sensors sel and the mixture's solid-angle density of wi."""
        c = np.maximum(dot(wi, N[sel]), 0.0)
        return c, (1 - Q_DIFFUSER) * c / np.pi + Q_DIFFUSER * diff.pdf(P[sel], wi)

    cos, dens = density(d, slice(None))
    ok = (cos > 0) & (dens > 0)
    w0 = np.where(ok, cos / np.where(ok, dens, 1.0), 0.0)
    pd = np.where(cos > 0, dens / np.maximum(cos, 1e-300), 0.0)

    def evalf(wi, sel):
        c, pdf = density(wi, sel)
        return np.repeat(c[:, None], 3, axis=1), pdf

    return d, cos, pd, w0, evalf


def trace_rays(ctx: Context, org, dirs, keys, settings, tmax=None, cache=None) -> np.ndarray:
    """One radiance estimate (n, 3) W/sr/m^2 per camera ray (org, unit dirs (n, 3)).

    tmax : optional (n,) limit of the first segment; beyond it a ray is black. cache : an
    IrradianceCache at which paths end at their first plain diffuse hit.
    """
    n = len(org)
    out = np.zeros((n, 3))
    S = camera_paths(org, dirs, keys)
    _run_cached(ctx, S, out, settings, cache, None, tmax)
    return out


def _run_cached(ctx, S, out, settings, cache, log, tmax0=None) -> None:
    """_run, with paths ending at the irradiance cache's records when ``cache`` is given
    (``log`` receives their use)."""
    if cache is not None:
        S.gather = np.ones(len(S.lane), bool)
    _run(ctx, S, out, settings, tmax0, cache, log)


def _run(ctx: Context, S: PathState, out: np.ndarray, settings, tmax0=None, cache=None,
         log=None) -> None:
    geom, mats = ctx.geom, ctx.mats
    bounces = 0 if settings.direct_only else settings.bounces
    max_seg = bounces + 16
    first = True
    while len(S.lane):
        if first and tmax0 is not None:
            h = geom.intersect(S.o, S.d, tmax=tmax0)
            clipped = ~h.hit & np.isfinite(tmax0)
            if np.any(clipped):  # beyond the aft plane: black
                S = S.take(~clipped)
                h = h.take(~clipped)
        else:
            h = geom.intersect(S.o, S.d)
        first = False
        if mats.mists:  # participating media: extinction and in-scattering on the segment
            advance(ctx, S, h, out)
        miss = ~h.hit
        if np.any(miss):
            distant_hits(ctx, S.take(miss), out)
        hit = np.flatnonzero(h.hit)
        if len(hit) == 0:
            break
        S = S.take(hit)
        S.vkey = segment_keys(S.key, S.seg)  # every decision at these hits
        H = h.take(hit)
        m = _materials_seen(ctx, S, H)
        k = mats.kind[m]
        keep = np.zeros(len(m), bool)       # lanes that continue
        # S holds this bounce's own compacted arrays (``take`` copies): each family writes
        # its own lanes in place after reading them; the prism redirection reads the old
        # directions after writing the new ones, so those stay apart when prisms are hit
        newS = S.shallow()
        if np.any(k == kinds.PRISM):
            newS.d = S.d.copy()
        spawn: list[PathState] = []         # extra lanes made by splitting (glass)
        _shade(Shading(ctx, S, H, m, newS, keep, out, bounces, spawn, settings, cache, log), k)
        if spawn:
            # state a later family added (a dielectric's d0/p0) after the split gets its
            # neutral value in the split lanes
            newS = PathState.concat([newS, *spawn])
            keep = np.concatenate([keep, *(rows.any_pos(x.beta) for x in spawn)])
        newS.seg = newS.seg + 1
        keep &= newS.seg <= max_seg
        S = newS.take(keep)


def _materials_seen(ctx, S: PathState, H) -> np.ndarray:
    """The material id (n,) each lane's hit is shaded with: antimatter's volumes passed
    through, mixtures of materials chosen, an illum seen from behind (or by a camera ray) and
    a mirror with an alternate material shown as that material."""
    geom, mats = ctx.geom, ctx.mats
    m = mats.surf_mat[H.surf]
    if ctx.anti_sub is not None:
        m, anti_pass, S.anti = antimatter.resolve(geom, mats, ctx.anti_sub, m, S.d, H, S.anti)
        m = np.where(anti_pass, 0, m)  # passes straight on, like an invisible surface
    if mats.mixtures:  # mixtures of materials: one material per lane, before shading
        m = choose_mixtures(mats, m, S.d, H, S.vkey)
    k = mats.kind[m]
    front = dot(S.d, H.N) < 0
    alt_ill = (k == kinds.ILLUM) & (S.primary | ~front)
    alt_mir = (k == kinds.MIRROR) & (mats.alt[m] >= 0)
    swap = alt_ill | alt_mir
    if np.any(swap):
        m = m.copy()
        m[swap] = np.maximum(mats.alt[m[swap]], 0)
    return m


def _shade(b: Shading, k: np.ndarray) -> None:
    """Emitters counted, then every family present shades its lanes (one boolean mask per
    family, which costs less than sorting the lanes; families in the order of their kind
    codes)."""
    mats, S, H = b.ctx.mats, b.S, b.H
    em = np.isin(k, _emitting(mats))
    if np.any(em):
        emitter_hits(b.ctx, S.take(em), H.take(em), b.m[em], b.out)
    for kind, fam in mats.families.items():
        if fam.event in (EMIT, MIXTURE):
            continue
        i = np.flatnonzero(k == kind)
        if len(i) == 0:
            continue
        if fam.event == PASS:  # invisible, antimatter, mist: straight on, MIS unchanged
            b.new.o[i] = offset_origins(H.P[i], H.N[i], H.eps[i], S.d[i])
            b.keep[i] = True
        elif fam.event == LOBES:
            _scatter(b, i, fam)
        else:
            fam.shade(b, i)


def _emitting(mats) -> list[int]:
    """Kind codes of the emitting families of a material table."""
    return [k for k, f in mats.families.items() if f.event == EMIT]


def _scatter(b: Shading, i: np.ndarray, fam) -> None:
    """The normal-material path at the lanes i: the family's lobes (with the patterns'
    colour and normal), the irradiance cache where it serves, next-event estimation, then a
    sampled direction with Russian roulette."""
    ctx, S, H, m, newS = b.ctx, b.S, b.H, b.m, b.new
    mats = ctx.mats
    bounces = b.bounces
    D = S.d[i]
    Ng = H.N[i]
    mm = m[i]
    n = np.where((dot(D, Ng) < 0)[:, None], Ng, -Ng)
    col = mats.color[mm]
    if np.any(mats.patterned[mm]):
        mult, n = pattern_and_normal(mats, m, i, H, D, n)
        col = col * mult
    lob = fam.lobes(mats, mm, i, H, D, n, col)
    depth = S.depth[i]
    keys = S.vkey[i]
    beta = S.beta[i]
    done = np.zeros(len(i), bool)
    if S.gather is not None and np.any(S.gather[i]):
        done = _gather(b, i, Ng, n, lob, S.gather[i] & (depth <= bounces), fam)
        newS.gather[i] = False  # only a path's first diffuse hit uses the cache
    # next-event estimation (Radiance's direct component); none beyond the bounce limit
    doit = (depth <= bounces) & ~done
    if np.any(doit):
        j = np.flatnonzero(doit)
        b.add(i[j], beta[j] * _nee_at(ctx, S, H, i, Ng, keys, lob, j))
    # continue the path
    cont = (depth < bounces) & ~done
    if not np.any(cont):
        b.keep[i] = False
        return
    u0 = uniform(keys, Dim.SCATTER, 0, 0)
    u1 = uniform(keys, Dim.SCATTER, 0, 1)
    u2 = uniform(keys, Dim.SCATTER, 0, 2)
    wi, w, pdf, delta, passthru, ok = lob.sample(u0, u1, u2)
    nb = beta * w
    ok &= cont
    # Russian roulette after rr_depth diffuse/glossy events, and only once the throughput has
    # fallen below RR_THRESHOLD of its start: survival q = throughput / threshold, so a
    # survivor goes on at the threshold weight and weights never grow. Paths in bright rooms
    # keep their first bounces deterministic: in a 0.8 furnace, roulette from the first
    # bounces made the number of bounces the main noise (2-3 % per sensor at 8192 paths).
    rr = (depth >= b.settings.rr_depth) & ok & ~passthru
    if np.any(rr):
        r = rows.max3(nb) / S.beta0[i]
        q = np.clip(r / RR_THRESHOLD, 0.05, 1.0)
        q = np.where(rr, q, 1.0)
        ur = uniform(keys, Dim.ROULETTE)
        survive = ur < q
        ok &= survive | ~rr
        nb = nb / q[:, None]
    newS.beta[i] = nb
    newS.d[i] = wi
    newS.o[i] = offset_origins(H.P[i], Ng, H.eps[i], wi)
    scat = ~passthru
    ii = i[scat]
    newS.pdf[ii] = pdf[scat]
    newS.delta[ii] = delta[scat]
    newS.vm[ii] = np.where(delta[scat], -2, -1)
    newS.prev[ii] = H.P[ii]
    newS.full[ii] = S.primary[ii]
    newS.depth[ii] = depth[scat] + (~delta[scat]).astype(int)
    newS.primary[ii] = False
    b.keep[i] = ok & rows.any_pos(nb)


#: throughput (relative to a path's start) below which Russian roulette may end a path
RR_THRESHOLD = 0.1


def _gather(b: Shading, i, Ng, n, lob, want, fam):
    """End paths at the irradiance cache (``daylum.trace.cache``) where a record serves.

    At plain diffuse hits the light leaving is rho/pi * (direct light by next-event
    estimation at full weight + the records' interpolated E_rest). Returns (len(i),) bool:
    the lanes ended here.
    """
    ctx, S, H = b.ctx, b.S, b.H
    done = np.zeros(len(i), bool)
    cand = np.flatnonzero(want & fam.cacheable(ctx.mats, b.m[i]))
    if len(cand) == 0:
        return done
    cache = b.cache
    rec, w, ok = cache.weights(H.P[i[cand]], n[cand])
    j = cand[ok]
    if len(j) == 0:
        return done
    rec, w = rec[ok], w[ok]
    beta, lane = S.beta[i], S.lane[i]
    c = _nee_at(ctx, S, H, i, Ng, S.vkey[i], lob, j, full_weight=True)
    rho = beta[j] * lob.cd[j] / np.pi
    Er = cache.value(rec, w)
    np.add.at(b.out, lane[j], beta[j] * c + rho * Er)
    if b.cache_log is not None:
        El = cache.E[rec] @ LUM  # (q, K) luminance of the records used
        num = np.einsum("qc,qkc,c->qk", rho, cache.E[rec], LUM)
        g = np.where(El > 0, w * num / np.where(El > 0, El, 1.0), 0.0)
        used = w > 0
        b.cache_log.append((np.repeat(lane[j], used.sum(axis=1)), rec[used], g[used]))
    done[j] = True
    return done


def _nee_dims(ctx, H, idx, Ng, keys, sub, full, anti=None):
    """NEE at hits idx with their vertex keys."""
    return nee(ctx, H.P[idx], Ng, H.eps[idx], keys, sub.evalf, full=full, anti=anti)


def _nee_at(ctx, S, H, i, Ng, keys, lob, j, full_weight=False):
    """Next-event estimates (len(j), 3) at the hits i[j] with lobes lob (rows j): every
    source at camera rays' first hits, one chosen by power elsewhere. full_weight: the
    lobe's sampling pdf counts as 0, so the estimates take the whole light (no MIS share
    left to scattered rays: the cache's gathering)."""
    c = np.zeros((len(j), 3))
    full = S.primary[i[j]]
    for fl in (True, False):
        s = np.flatnonzero(full == fl)
        if len(s):
            jj = j[s]
            c[s] = _nee_dims(ctx, H, i[jj], Ng[jj], keys[jj],
                             _SubLobes(lob, jj, full_weight), fl, S.anti[i[jj]])
            if getattr(ctx, "sky_basis", None) is not None:  # sky samples of these paths
                ctx.sky_basis.flush(S.lane[i[jj]], S.beta[i[jj]], direct=False)
    return c


class _SubLobes:
    """Lobe evaluation for the rows sel of a Lobes object (with zero pdf if full_weight)."""

    def __init__(self, lob, sel, full_weight=False):
        self.lob = lob
        self.sel = sel
        self.full_weight = full_weight

    def evalf(self, wi, lanes):
        fc, pdf = self.lob.eval(wi, self.sel[lanes])
        return fc, (np.zeros(len(wi)) if self.full_weight else pdf)
