"""Participating media (``mist``) along path segments: extinction and single scattering.

A path lane carries ``med``, the mist material id of the volume it travels in (-1: none),
found for a new path by following its first ray to the next mist surface (left through its
back: the origin is inside) and changed at every mist surface it passes. Over a segment of
length t inside mist m the throughput is multiplied by exp(-ext t), and the sources m names
scatter into the segment: one distance s drawn in [0, t] (density proportional to
exp(-ext_mean s)), a light sample from the point there, Henyey-Greenstein phase, a shadow ray
(``daylum.trace.shadow.transmit``, which attenuates in mist too). Paths are not scattered by
the medium, so the scattered light is single scattering of the named sources, as in rtrace;
there is nothing for scattered paths to count twice.

Source-only mists (no extinction or albedo of their own, Radiance's light-beam cones) are no
medium: a lane carries ``msrc``, a bit mask of the source-only volumes it is in (found and
updated the same way), and inside a medium their sources scatter too, with the medium's
coefficients. A volume with its own extinction entered inside another is refused.
"""

from __future__ import annotations

import numpy as np

from daylum.core.rng import Dim, segment_keys, uniform
from daylum.core.sampling import dot, uniform_cone
from daylum.errors import SceneError
from daylum.geometry.hits import continue_origins
from daylum.lights.local import local_emission, spot_factor
from daylum.materials import kinds
from daylum.materials.mist import MAX_PROBE, extinction_mists, next_crossing, phase, source_bits
from daylum.trace.shadow import transmit


def start_medium(ctx, org, D) -> np.ndarray:
    """Mist material id (n,) of the volume each origin lies in (-1: none)."""
    mid, leaving = next_crossing(ctx.geom, ctx.mats, org, D)
    return np.where(leaving, mid, -1)


def start_sources(ctx, org, D) -> np.ndarray:
    """(n,) int64 bit masks of the source-only mist volumes each origin lies in: along the
    first ray, every such mist whose surface is first met from its back."""
    mats, geom = ctx.mats, ctx.geom
    bits = source_bits(mats)
    n = len(org)
    inside = np.zeros(n, np.int64)
    seen = np.zeros(n, np.int64)
    if not bits:
        return inside
    bit_of = np.full(len(mats.kind), -1)
    for mid, k in bits.items():
        bit_of[mid] = k
    live = np.arange(n)
    o = np.array(org, float)
    for _ in range(MAX_PROBE):
        if len(live) == 0:
            break
        h = geom.intersect(o[live], D[live])
        m = np.where(h.hit, mats.surf_mat[np.maximum(h.surf, 0)], 0)
        b = np.where(h.hit, bit_of[m], -1)
        sel = b >= 0
        li = live[sel]
        bit = np.left_shift(np.int64(1), b[sel].astype(np.int64))
        first = (seen[li] & bit) == 0
        back = dot(D[li], h.N[sel]) > 0
        inside[li[first & back]] |= bit[first & back]
        seen[li] |= bit
        on = h.hit
        lo = live[on]
        o[lo], _ = continue_origins(h.P[on], h.N[on], h.eps[on], D[lo])
        live = lo
    return inside


def _sources(ctx, mid: int, mask: int = 0):
    """The named sources of mist mid and of the source-only mists in bit mask ``mask``:
    (local source indices, distant source indices)."""
    cache = ctx.__dict__.setdefault("_mist_sources", {})
    if (mid, mask) not in cache:
        names = set(ctx.mats.mists[mid].sources)
        for smid, k in source_bits(ctx.mats).items():
            if mask >> k & 1:
                names |= set(ctx.mats.mists[smid].sources)
        lights = ctx.lights
        loc = [i for i, s in enumerate(lights.local) if ctx.geom.surfaces[s.surf].id in names]
        far = [int(s) for s in getattr(lights, "suns", ())
               if ctx.mats.distant_surfaces[int(s)].prim.id in names]
        cache[(mid, mask)] = (loc, far)
    return cache[(mid, mask)]


def advance(ctx, S, h, out: np.ndarray) -> None:
    """Apply the medium to the segments just intersected (hits h of the lanes S): in-scattered
    light into ``out``, extinction into S.beta, and S.med updated at mist surfaces."""
    mats = ctx.mats
    if S.med is None:
        S.med = start_medium(ctx, S.o, S.d)
        S.msrc = start_sources(ctx, S.o, S.d)
    med, msrc = S.med, S.msrc
    inside = np.flatnonzero(med >= 0)
    for mid in np.unique(med[inside]):
        jm = inside[med[inside] == mid]
        mist = mats.mists[int(mid)]
        if np.any(mist.scatter > 0):
            for mask in np.unique(msrc[jm]):
                j = jm[msrc[jm] == mask]
                t = h.t[j]
                _inscatter(ctx, S, j, np.where(np.isfinite(t), t, _far(ctx)), int(mid), out,
                           int(mask))
        with np.errstate(invalid="ignore", over="ignore"):
            att = np.exp(-np.outer(h.t[jm], mist.ext))
        S.beta[jm] *= np.where(np.isnan(att), 0.0, att)
    hit = np.flatnonzero(h.hit)
    m = mats.surf_mat[h.surf[hit]]
    bits = source_bits(mats)
    if bits:
        for smid, k in bits.items():
            c = hit[m == smid]
            if len(c):
                entering = dot(S.d[c], h.N[c]) < 0
                bit = np.int64(1) << np.int64(k)
                msrc = msrc.copy()
                msrc[c] = np.where(entering, msrc[c] | bit, msrc[c] & ~bit)
        S.msrc = msrc
    cross = extinction_mists(mats)[m]
    if np.any(cross):
        c = hit[cross]
        entering = dot(S.d[c], h.N[c]) < 0
        _refuse_nesting(mats, med[c], m[cross], entering)
        med = med.copy()
        med[c] = np.where(entering, m[cross], -1)
        S.med = med


def _refuse_nesting(mats, cur, new, entering) -> None:
    """A lane inside mist volume cur that enters a volume of another mist material new, or
    leaves one it was not in: nested or overlapping mist, which Radiance adds together (the
    inner extinction added, its sources joining) and daylum does not model (one medium at a
    time). Refused, located at the inner mist, rather than traced wrongly."""
    bad = (cur >= 0) & (cur != new)
    if not np.any(bad):
        return

    k = int(np.flatnonzero(bad)[0])
    inner, outer = mats.mods[int(new[k])].prim, mats.mods[int(cur[k])].prim
    if not entering[k]:
        inner, outer = outer, inner
    raise SceneError(f"mist '{inner.id}' lies inside (or overlaps) mist '{outer.id}': nested "
                     "mist volumes are not supported (daylum traces one medium at a time)",
                     inner.file, inner.line)


def _far(ctx) -> float:
    lo, hi = ctx.geom.bounds
    return float(np.linalg.norm(np.asarray(hi) - np.asarray(lo))) + 1.0


def _inscatter(ctx, S, j, t, mid, out, mask=0) -> None:
    """Single scattering of mist mid's sources (and those of the source-only mists in bit mask
    ``mask``) into the segments (length t) of lanes j."""
    mats, lights = ctx.mats, ctx.lights
    mist = mats.mists[mid]
    loc, far = _sources(ctx, mid, mask)
    if not loc and not far:
        return
    keys = segment_keys(S.key[j], S.seg[j])
    u = [uniform(keys, Dim.MEDIUM, 0, k) for k in range(4)]
    em = max(float(mist.ext.mean()), 1e-12)
    q = -np.expm1(-em * t)  # P(s < t) for the exponential density
    s = -np.log1p(-u[0] * q) / em
    pdf_s = em * np.exp(-em * s) / np.maximum(q, 1e-300)
    D = S.d[j]
    x = S.o[j] + s[:, None] * D
    w = S.beta[j] * np.exp(-np.outer(s, mist.ext)) * mist.scatter / pdf_s[:, None]
    contrib = np.zeros((len(j), 3))
    for i in loc:
        src = lights.local[i]
        wi, dist, pdf, y, ny = src.sample(x, u[1], u[2], u[3])
        Le = local_emission(mats, src, wi, dist, y, ny)
        if mats.kind[src.mat] == kinds.SPOT:
            Le = Le * np.asarray(spot_factor(mats, src.mat, dist, src.flen)).reshape(-1, 1)
        ok = (pdf > 0) & np.any(Le > 0, axis=1)
        if not np.any(ok):
            continue
        T = transmit(ctx.geom, mats, x[ok], wi[ok], dist[ok],
                     np.full(ok.sum(), mats.kind[src.mat] == kinds.GLOW),
                     np.full(ok.sum(), src.surf))
        ph = phase(mist.g, dot(wi[ok], D[ok]))
        contrib[ok] += Le[ok] * T * (ph / pdf[ok])[:, None]
    ds = lights.distant
    for sidx in far:
        axis = np.broadcast_to(ds.dirs[sidx], x.shape).copy()
        wi = uniform_cone(axis, np.full(len(x), ds.cosh[sidx]), u[1], u[2])
        which = ds.which(wi)
        Le = ds.emission(wi, x, np.where(which == sidx, sidx, -1))
        T = transmit(ctx.geom, mats, x, wi, np.full(len(x), np.inf), np.zeros(len(x), bool))
        ph = phase(mist.g, dot(wi, D))
        contrib += Le * T * (ph * ds.omega[sidx])[:, None]
    np.add.at(out, S.lane[j], w * contrib)
