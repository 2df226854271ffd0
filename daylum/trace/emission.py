"""Light found by scattered rays, counted once (the light-bookkeeping rules of the language).

A ray that reaches an emitter adds its radiance times the MIS weight that complements the
next-event estimate made at the ray's last scattering point:

- light, spotlight, illum (front side), glow with maxrad > 0: sampled directly, so a
  scattered ray adds the power-heuristic share pb^2 / (pb^2 + pl^2), and all of it after a
  specular event (which next-event estimation cannot follow). A spotlight is counted by
  next-event estimation only (its focal-distance rule is not a radiance). A glow's maxrad is
  Radiance's radius for shadow tests; the light beyond it arrives all the same (in Radiance
  through the interreflection calculation), so daylum samples the glow at any distance.
- glow with maxrad = 0: never sampled directly, counted in full.
- glow with maxrad < 0: only seen by camera rays; lights nothing.
- the back of a light, spotlight or glow is black and stops the ray.
- distant sources: a sun (light) like a local source, the glowing sky with the MIS share
  against the sky map / portal sampling.
- refraction by dielectric faces is followed by shadow rays too: a ray refracted since its
  last scattering point keeps that point's MIS state, and the light-sampling density is the
  one of the direction that left the point (``d0``); where that direction does not reach the
  source on a straight line, light sampling cannot find the path and the ray counts in full.
"""

from __future__ import annotations

import numpy as np

from daylum.core.sampling import dot, mis
from daylum.lights.virtual_prism import PrismLocal, cover_base
from daylum.materials import kinds
from daylum.materials.resolve import chain_colour
from daylum.trace.nee import ALL_SOURCES
from daylum.trace.shadow import straight_hit


def _bent(S) -> np.ndarray:
    """(n,) bool: the lanes refracted since their last scattering point."""
    if S.d0 is None:
        return np.zeros(len(S.lane), bool)
    return np.all(S.p0 == S.prev, axis=1) & ~S.delta


def distant_hits(ctx, S, out: np.ndarray) -> None:
    """Add the distant sources seen by escaping rays S (a state dict of the missing lanes)."""
    ds = ctx.lights.distant
    if ds is None or len(S.lane) == 0:
        return
    D = S.d
    src = ds.which(D)
    has = src >= 0
    if not np.any(has):
        return
    kind = np.where(has, ds.kind[np.maximum(src, 0)], -1)
    maxrad = np.where(has, ds.maxrad[np.maximum(src, 0)], 0.0)
    prim = S.primary
    delta = S.delta
    w = np.zeros(len(D))
    light = kind != kinds.GLOW
    light &= has
    # a distant light (sun) is sampled at every vertex
    if np.any(light):
        pl = 1.0 / ds.omega[np.maximum(src, 0)]
        bent = _bent(S)
        if np.any(bent):  # light sampling aimed along d0: it found the sun only there
            pl = np.where(bent & (ds.which(np.where(bent[:, None], S.d0, D)) != src), 0.0,
                          pl)
        pb = S.pdf
        w = np.where(light, np.where(delta | prim | (pl == 0), 1.0, mis(pb, pl)), w)
        # the sun seen in one mirror or through one prism (after a diffuse event) is counted
        # by its virtual source
        vm = S.vm
        if len(ctx.lights.virtual):
            vm = np.where(vm >= 0, vm % cover_base(len(ctx.geom.surfaces)), vm)
        for v in ctx.lights.virtual:
            w = np.where(light & delta & np.isin(vm, v.keys) & (src == v.sun), 0.0, w)
    glow = has & (kind == kinds.GLOW)
    if np.any(glow):
        visible = (maxrad >= 0) | prim
        if ctx.lights.sky is not None:
            i = np.flatnonzero(glow & ~delta & ~prim & (maxrad >= 0))
            wg = np.where(visible, 1.0, 0.0)
            if len(i):
                Di = np.where(_bent(S)[i][:, None], S.d0[i], D[i]) if S.d0 is not None else D[i]
                pl = ctx.lights.sky_pdf(S.prev[i], Di)
                pb = S.pdf[i]
                wg[i] = np.where(pl > 0, mis(pb, pl), 1.0)
        else:
            wg = np.where(visible, 1.0, 0.0)
        w = np.where(glow, wg, w)
    sel = np.flatnonzero(w > 0)
    if len(sel) == 0:
        return
    Le = ds.emission(D[sel], S.o[sel], src[sel])
    basis = getattr(ctx, "sky_basis", None)
    if basis is not None:  # daylight coefficients: the glowing sky per bin, not in RGB
        g = glow[sel]
        j = sel[g]
        basis.add(S.lane[j], D[j], S.beta[j] * Le[g] * w[j, None],
                  (S.depth[j] == 1) & ~S.delta[j])
        sel, Le = sel[~g], Le[~g]
    np.add.at(out, S.lane[sel], S.beta[sel] * Le * w[sel, None])


def emitter_hits(ctx, S, H, m: np.ndarray, out: np.ndarray) -> None:
    """Add the emission of light-material surfaces hit by rays S (hits H, materials m)."""
    mats = ctx.mats
    lights = ctx.lights
    k = mats.kind[m]
    D = S.d
    front = dot(D, H.N) < 0
    prim = S.primary
    delta = S.delta | prim
    maxrad = mats.maxrad[m]
    src = lights.light_of_surf[H.surf]
    sampled = src >= 0
    # which hits count, before MIS
    count = front.copy()
    spot = k == kinds.SPOT
    if np.any(spot):
        # a sampled source's own axis (an instanced copy's is turned with its instance)
        aim = np.where(sampled[:, None], lights.src_aim[np.maximum(src, 0)], mats.spot_aim[m]) \
            if lights.nlocal else mats.spot_aim[m]
        cone = -np.einsum("ij,ij->i", D, aim) >= mats.spot_cos[m]
        count &= ~spot | cone
    glow = k == kinds.GLOW
    count &= ~glow | (maxrad >= 0) | prim
    if not np.any(count):
        return
    w = np.ones(len(m))
    shared = count & sampled & ~delta
    if np.any(shared):
        i = np.flatnonzero(shared)
        pl = np.zeros(len(i))
        bent = _bent(S)
        for s in np.unique(src[i]):
            sel = np.flatnonzero(src[i] == s)
            j = i[sel]
            p = lights.local[s].pdf(S.prev[j], D[j], H.t[j], H.N[j])
            b = np.flatnonzero(bent[j])
            if len(b):  # light sampling's density of the direction that left prev
                p[b] = _straight_pdf(ctx, lights.local[s], S.prev[j[b]], S.d0[j[b]])
            if lights.nlocal <= ALL_SOURCES:
                psel = 1.0
            else:
                psel = np.where(S.full[j], 1.0, lights.select_probs(S.prev[j])[:, s])
            pl[sel] = psel * p
        pb = S.pdf[i]
        w[i] = np.where(pl > 0, mis(pb, pl), 1.0)
        # spotlights are counted by next-event estimation alone
        w[i] = np.where(k[i] == kinds.SPOT, 0.0, w[i])
    # a source seen in one mirror, or through one prism in a direction that points into its
    # virtual source, right after a diffuse event is counted by that virtual source
    vl = getattr(lights, "virtual_local", ())
    if vl:
        vm = S.vm
        cover = np.where(vm >= 0, vm // cover_base(len(ctx.geom.surfaces)) - 1, -1)
        for j, v in enumerate(vl):
            hit = cover == j if isinstance(v, PrismLocal) else np.isin(vm, v.keys)
            w = np.where(S.delta & hit & (src == v.src), 0.0, w)
    w = np.where(count, w, 0.0)
    sel = np.flatnonzero(w > 0)
    if len(sel) == 0:
        return
    Le = np.broadcast_to(mats.color[m[sel]], (len(sel), 3)).copy()
    mm = m[sel]
    for mid in np.unique(mm):
        chain = mats.chains[mid]
        if chain:
            j = np.flatnonzero(mm == mid)
            g = sel[j]
            Le[j] *= chain_colour(mats, chain, H.surf[g], H.P[g], D[g], H.N[g], H.t[g])
    np.add.at(out, S.lane[sel], S.beta[sel] * Le * w[sel, None])


def _straight_pdf(ctx, src, x, d0):
    """Light sampling's solid-angle density (k,) of source src for directions d0 (k, 3) from
    points x: 0 where the straight line misses it (the refracted path was not sampled)."""

    t, N, ok = straight_hit(ctx.geom, x, d0, src.surf)
    p = np.zeros(len(x))
    if np.any(ok):
        p[ok] = src.pdf(x[ok], d0[ok], t[ok], N[ok])
    return p
