"""Next-event estimation: light sampled directly from shading points, with MIS weights.

At a vertex every distant light source (sun) gets one sample, the glowing sky one sample (its
tabulated map mixed with the window portals), and the local sources either one sample each
(``full``: sensor points and first camera hits) or one source chosen by power. The weights
are the power heuristic against the BSDF sampling of the same vertex, so that a scattered
ray reaching the same source adds the complementary share (see ``daylum.trace.emission``).
"""

from __future__ import annotations

import numpy as np

from daylum.core.rng import Dim, r2, uniform
from daylum.core.sampling import dot, mis, uniform_cone
from daylum.geometry.hits import offset_origins
from daylum.materials import kinds
from daylum.trace.shadow import reach, transmit

#: up to this many local sources are all sampled at every vertex (else one, chosen by
#: power over distance squared); sensor points and first camera hits sample all of them
ALL_SOURCES = 2
#: a spotlight's direction-vector length is the distance of its focal point behind the surface
SPOT_FOCAL = True


def _pair(keys, lanes, dim: Dim, index: int, qmc, comp: int = 0):
    """Components comp, comp + 1 of decision (dim, index) for the lanes: low-discrepancy when
    qmc is given."""
    if qmc is None:
        return uniform(keys[lanes], dim, index, comp), uniform(keys[lanes], dim, index, comp + 1)
    return r2(qmc[0][lanes], qmc[1][lanes], dim, index, comp)


def local_emission(mats, src, wi, dist, y, ny):
    """Radiance (k, 3) leaving source ``src`` at points y towards -wi (0 off the front/cone)."""
    m = src.mat
    k = mats.kind[m]
    Le = np.broadcast_to(mats.color[m], (len(wi), 3)).copy()
    chain = mats.chains[m]
    front = dot(wi, ny) < 0
    f = np.flatnonzero(front)
    if chain and len(f):  # in the instance's coordinates for an instanced emitter
        from daylum.materials.resolve import chain_colour

        # only where light leaves: seen edge-on or from behind a source gives none, and its
        # pattern is not evaluated there (source.cal's flatcorr divides by Rdot = 0)
        Le[f] *= chain_colour(mats, chain, np.full(len(f), src.surf), y[f], wi[f], ny[f],
                              dist[f])
    ok = front
    # the axis and radius of this source in world coordinates (an instanced copy's own)
    if k == kinds.SPOT:
        ok = ok & (-(wi @ src.aim) >= mats.spot_cos[m])
    if k == kinds.GLOW:
        ok = ok & (dist <= src.maxrad)
    return np.where(ok[:, None], Le, 0.0)


def spot_factor(mats, m, dist, flen=None):
    """Radiance's focal-distance rule: solid angle computed from d + flen instead of d.

    flen : the focal distance in world units (an instanced copy's); default the material's."""
    if not SPOT_FOCAL or mats.kind[m] != kinds.SPOT:
        return 1.0
    f = mats.spot_flen[m] if flen is None else flen
    return (dist / (dist + f)) ** 2


def nee(ctx, P, Ng, eps, keys, evalf, full: bool, qmc=None, anti=None):
    """Direct light at shading points (before the path throughput).

    P, Ng (m, 3) hit points and geometric normals; eps (m,) offsets; keys (m,) the vertex keys
    (``daylum.core.rng.segment_keys``); evalf(wi, sel) -> (f|cos| (k, 3), bsdf
    pdf (k,)) for the lanes ``sel``; full : sample every local source once; qmc : optional
    (seq, skey) for low-discrepancy light samples (see ``daylum.core.rng.r2``); anti :
    (m,) antimatter volume each point lies in (-1: none).
    Returns (m, 3) radiance-weighted contributions f |cos| Le T w / pdf.
    """
    lights = ctx.lights
    mats = ctx.mats
    m = len(P)
    out = np.zeros((m, 3))
    reqs = []  # (lanes, wi, tmax, f*w/pdf, Le, from_glow, target surface, source tag)

    # ---- local sources
    nl = lights.nlocal
    if nl:
        if full or nl <= ALL_SOURCES:
            plan = [(i, np.arange(m), np.ones(m)) for i in range(nl)]
        else:
            u = uniform(keys, Dim.LOCAL_PICK)
            probs = lights.select_probs(P)
            cdf = np.cumsum(probs, axis=1)
            pick = np.minimum((u[:, None] >= cdf).sum(axis=1), nl - 1)
            psel_all = probs[np.arange(m), pick]
            order = np.argsort(pick, kind="stable")
            bounds = np.searchsorted(pick[order], np.arange(nl + 1))
            plan = []
            for i in range(nl):
                if bounds[i + 1] > bounds[i]:
                    ln = order[bounds[i]:bounds[i + 1]]
                    plan.append((i, ln, psel_all[ln]))
        for i, lanes, psel in plan:
            src = lights.local[i]
            u1, u2 = _pair(keys, lanes, Dim.LOCAL_SOURCE, i, qmc)
            u3 = uniform(keys[lanes], Dim.LOCAL_SOURCE, i, 2)
            x = P[lanes]
            wi, dist, pdf, y, ny = src.sample(x, u1, u2, u3)
            Le = local_emission(mats, src, wi, dist, y, ny)
            good = (pdf > 0) & np.any(Le > 0, axis=1)
            if not np.any(good):
                continue
            lanes, wi, dist, pdf, Le = lanes[good], wi[good], dist[good], pdf[good], Le[good]
            psel = psel[good]
            fc, pb = evalf(wi, lanes)
            pl = psel * pdf
            if mats.kind[src.mat] == kinds.SPOT:
                w = np.ones(len(lanes))
                Le = Le * spot_factor(mats, src.mat, dist, src.flen)[:, None]
            else:
                w = mis(pl, pb)
            c = fc * (w / pl)[:, None]
            keep = np.any(c * Le > 0, axis=1)
            if np.any(keep):
                glow = np.full(keep.sum(), mats.kind[src.mat] == kinds.GLOW)
                reqs.append((lanes[keep], wi[keep], dist[keep], c[keep], Le[keep], glow,
                             np.full(keep.sum(), src.surf), np.full(keep.sum(), i)))

    # ---- distant light sources (sun)
    dist_set = lights.distant
    for j, s in enumerate(lights.suns):
        u1, u2 = _pair(keys, np.arange(m), Dim.SUN, j, qmc)
        axis = np.broadcast_to(dist_set.dirs[s], (m, 3)).copy()
        cosmax = np.full(m, dist_set.cosh[s])
        wi = uniform_cone(axis, cosmax, u1, u2)
        src = dist_set.which(wi)
        Le = dist_set.emission(wi, P, np.where(src == s, s, -1))
        lanes = np.arange(m)
        fc, pb = evalf(wi, lanes)
        pl = np.full(m, 1.0 / dist_set.omega[s])
        w = mis(pl, pb)
        c = fc * (w / pl)[:, None]
        keep = np.any(c * Le > 0, axis=1)
        if np.any(keep):
            reqs.append((lanes[keep], wi[keep], np.full(keep.sum(), np.inf), c[keep], Le[keep],
                         np.zeros(keep.sum(), bool), np.full(keep.sum(), -1),
                         np.full(keep.sum(), -2 - s)))

    # ---- the sun seen in planar mirrors and through prisms (virtual sources; counted here
    # only: a scattered ray reaching the sun by that surface after a diffuse event adds nothing)
    for j, v in enumerate(lights.virtual):
        lanes = np.flatnonzero(v.usable(P))
        if len(lanes) == 0:
            continue
        u1, u2 = _pair(keys, lanes, Dim.VIRTUAL_SUN, j, qmc)
        axis = np.broadcast_to(v.dir, (len(lanes), 3)).copy()
        cone = dist_set.cosh[v.sun] if getattr(v, "spread", None) is None else v.spread
        wi = uniform_cone(axis, np.full(len(lanes), cone), u1, u2)
        fc, _ = evalf(wi, lanes)
        keep = np.any(fc > 0, axis=1)
        if not np.any(keep):
            continue
        lanes, wi, fc = lanes[keep], wi[keep], fc[keep]
        org = offset_origins(P[lanes], Ng[lanes], eps[lanes], wi)
        T1, Pm, Nm, ok = reach(ctx.geom, mats, org, wi, v.surfs)
        if not np.any(ok):
            continue
        lanes, wi, fc, T1, Pm, Nm = lanes[ok], wi[ok], fc[ok], T1[ok], Pm[ok], Nm[ok]
        tm = np.einsum("ij,ij->i", Pm - P[lanes], wi)
        wr, coef = v.bounce(mats, dist_set.dirs[v.sun], wi, Pm, Nm, tm)
        src = dist_set.which(wr)
        Le = dist_set.emission(wr, Pm, np.where(src == v.sun, v.sun, -1))
        c = fc * Le * T1 * coef * (2 * np.pi * (1 - cone))  # / the cone's density
        good = np.any(c > 0, axis=1)
        if np.any(good):
            o2 = offset_origins(Pm[good], Nm[good], ctx.geom.eps_at(Pm[good]), wr[good])
            T2 = transmit(ctx.geom, mats, o2, wr[good], np.full(good.sum(), np.inf),
                          np.zeros(good.sum(), bool))
            np.add.at(out, lanes[good], c[good] * T2)
    if getattr(lights, "virtual_local", None):  # local sources in planar mirrors, prisms
        from daylum.trace.virtual_local import virtual_local_nee

        virtual_local_nee(ctx, P, Ng, eps, keys, evalf, qmc, out)

    # ---- the glowing sky: tabulated map mixed with window portals
    if lights.sky is not None:
        u0 = uniform(keys, Dim.SKY, 0, 0)
        u1 = uniform(keys, Dim.SKY, 0, 1)
        u2, u3 = _pair(keys, np.arange(m), Dim.SKY, 0, qmc, comp=2)
        wi = lights.sky.sample(u1, u2, u3)
        if lights.portals is not None:
            use_p = u0 < lights.q_portal
            if np.any(use_p):
                if full:  # sensors and first camera hits: projected-solid-angle portals
                    wi[use_p] = lights.portals.sample_mixed(
                        P[use_p], Ng[use_p], u2[use_p], u3[use_p],
                        uniform(keys[use_p], Dim.SKY, 0, 4))
                else:
                    wi[use_p] = lights.portals.sample(P[use_p], u2[use_p], u3[use_p])
        src = dist_set.which(wi)
        isglow = np.isin(src, dist_set.glow_idx)
        src = np.where(isglow & (dist_set.maxrad[np.maximum(src, 0)] >= 0), src, -1)
        Le = dist_set.emission(wi, P, src)
        lanes = np.arange(m)
        good = np.any(Le > 0, axis=1)
        if np.any(good):
            lanes, wi, Le = lanes[good], wi[good], Le[good]
            # MIS weights with the portals' solid-angle density (the one scattered rays
            # use), the estimate divided by the density the directions were drawn with
            pl = lights.sky_pdf(P[lanes], wi)
            pa = lights.sky_pdf(P[lanes], wi, Ng[lanes]) if full else pl
            fc, pb = evalf(wi, lanes)
            ok = (pl > 0) & (pa > 0)
            with np.errstate(divide="ignore", invalid="ignore"):
                w = mis(pl, pb)
                c = np.where(ok[:, None], fc * (w / np.where(ok, pa, 1.0))[:, None], 0.0)
            keep = np.any(c * Le > 0, axis=1)
            if np.any(keep):
                reqs.append((lanes[keep], wi[keep], np.full(keep.sum(), np.inf), c[keep],
                             Le[keep], np.ones(keep.sum(), bool), np.full(keep.sum(), -1),
                             np.full(keep.sum(), -1)))

    if not reqs:
        return out
    lanes = np.concatenate([r[0] for r in reqs])
    wi = np.concatenate([r[1] for r in reqs])
    tmax = np.concatenate([r[2] for r in reqs])
    c = np.concatenate([r[3] for r in reqs])
    Le = np.concatenate([r[4] for r in reqs])
    glow = np.concatenate([r[5] for r in reqs])
    target = np.concatenate([r[6] for r in reqs])
    tag = np.concatenate([r[7] for r in reqs])
    org = offset_origins(P[lanes], Ng[lanes], eps[lanes], wi)
    tmax0 = tmax - np.einsum("ij,ij->i", org - P[lanes], wi)
    T, D2, P2, N2, bent = transmit(ctx.geom, mats, org, wi, tmax0, glow, target,
                                   getattr(ctx, "anti_sub", None),
                                   None if anti is None else anti[lanes], exits=True)
    if np.any(bent):  # refracted by dielectrics: the light of where the ray arrives
        Le = Le.copy()
        Le[bent] = _bent_emission(lights, mats, P[lanes[bent]], D2[bent], P2[bent], N2[bent],
                                  tmax[bent], tag[bent])
    contrib = c * Le * T
    if getattr(ctx, "sky_basis", None) is not None:  # daylight coefficients: the sky per bin
        sky = glow & (target < 0)                    # (local glows have their surface),
        ctx.sky_basis.hold(lanes[sky], D2[sky], contrib[sky])  # in the direction it leaves
        contrib[sky] = 0.0
    np.add.at(out, lanes, contrib)
    return out


def _bent_emission(lights, mats, x, D, y, ny, dist, tag):
    """Radiance (k, 3) that shadow rays refracted on their way (by dielectric faces) bring
    back from their source: tag >= 0 the local source of that number, reached at y (normal
    ny), -1 the sky, -2 - s the distant source s, both seen in the final direction D."""
    out = np.zeros((len(D), 3))
    for t in np.unique(tag):
        j = np.flatnonzero(tag == t)
        if t >= 0:
            src = lights.local[int(t)]
            out[j] = local_emission(mats, src, D[j], dist[j], y[j], ny[j])
            continue
        ds = lights.distant
        which = ds.which(D[j])
        if t == -1:
            ok = np.isin(which, ds.glow_idx) & (ds.maxrad[np.maximum(which, 0)] >= 0)
        else:
            ok = which == -2 - t
        out[j] = ds.emission(D[j], x[j], np.where(ok, which, -1))
    return out
