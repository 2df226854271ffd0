"""Next-event estimation: light sampled directly from shading points, with MIS weights.

At a vertex every distant light source (sun) gets one sample, the glowing sky one sample (its
tabulated map mixed with the window portals), and the local sources either one sample each
(``full``: sensor points and first camera hits) or one source chosen by power. The weights
are the power heuristic against the BSDF sampling of the same vertex, so that a scattered
ray reaching the same source adds the complementary share (see ``daylum.trace.emission``).
"""

from __future__ import annotations

import numpy as np

from daylum.core.rng import Dim, pair, uniform
from daylum.core.sampling import mis, uniform_cone
from daylum.geometry.hits import offset_origins
from daylum.lights.local import local_emission, spot_factor
from daylum.materials import kinds
from daylum.trace.shadow import reach, transmit
from daylum.trace.virtual_local import virtual_local_nee

#: up to this many local sources are all sampled at every vertex (else one, chosen by
#: power over distance squared); sensor points and first camera hits sample all of them
ALL_SOURCES = 2


def nee(ctx, P, Ng, eps, keys, evalf, full: bool, qmc=None, anti=None):
    """Direct light at shading points (before the path throughput).

    P, Ng (m, 3) hit points and geometric normals; eps (m,) offsets; keys (m,) the vertex keys
    (``daylum.core.rng.segment_keys``); evalf(wi, sel) -> (f|cos| (k, 3), bsdf
    pdf (k,)) for the lanes ``sel``; full : sample every local source once; qmc : optional
    (seq, skey) for low-discrepancy light samples (see ``daylum.core.rng.r2``); anti :
    (m,) antimatter volume each point lies in (-1: none).
    Returns (m, 3) radiance-weighted contributions f |cos| Le T w / pdf.

    Each kind of source adds shadow-ray requests (lanes, wi, tmax, f*w/pdf, Le, from_glow,
    target surface, source tag) that are traced together; the virtual suns and virtual local
    sources trace their own two-segment paths.
    """
    lights = ctx.lights
    m = len(P)
    out = np.zeros((m, 3))
    v = _Vertex(ctx, P, Ng, eps, keys, evalf, full, qmc)
    reqs = []
    if lights.nlocal:
        reqs += _local_requests(v)
    reqs += _sun_requests(v)
    _virtual_suns(v, out)
    if getattr(lights, "virtual_local", None):  # local sources in planar mirrors, prisms
        virtual_local_nee(ctx, P, Ng, eps, keys, evalf, qmc, out)
    if lights.sky is not None:
        reqs += _sky_requests(v)
    if reqs:
        _trace_requests(v, reqs, anti, out)
    return out


class _Vertex:
    """The shading points of one next-event estimate and what every source kind needs."""

    def __init__(self, ctx, P, Ng, eps, keys, evalf, full, qmc):
        self.ctx, self.P, self.Ng, self.eps, self.keys = ctx, P, Ng, eps, keys
        self.evalf, self.full, self.qmc = evalf, full, qmc
        self.m = len(P)


def _request(lanes, wi, tmax, c, Le, glow, target, tag, keep):
    """One batch of shadow-ray requests, the rows ``keep`` of the given arrays."""
    k = int(keep.sum())
    return (lanes[keep], wi[keep], np.broadcast_to(tmax, len(keep))[keep], c[keep], Le[keep],
            np.broadcast_to(glow, len(keep))[keep], np.full(k, target) if np.ndim(target) == 0
            else target[keep], np.full(k, tag))


def _local_plan(v):
    """(source, lanes, selection probability) of the local sources sampled at each lane:
    every source (``full``, or few of them) or one chosen by power over distance squared."""
    lights, m = v.ctx.lights, v.m
    nl = lights.nlocal
    if v.full or nl <= ALL_SOURCES:
        return [(i, np.arange(m), np.ones(m)) for i in range(nl)]
    u = uniform(v.keys, Dim.LOCAL_PICK)
    probs = lights.select_probs(v.P)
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
    return plan


def _local_requests(v) -> list:
    """Shadow-ray requests towards points sampled on the local sources."""
    mats, lights = v.ctx.mats, v.ctx.lights
    reqs = []
    for i, lanes, psel in _local_plan(v):
        src = lights.local[i]
        u1, u2 = pair(v.keys, lanes, Dim.LOCAL_SOURCE, i, v.qmc)
        u3 = uniform(v.keys[lanes], Dim.LOCAL_SOURCE, i, 2)
        wi, dist, pdf, y, ny = src.sample(v.P[lanes], u1, u2, u3)
        Le = local_emission(mats, src, wi, dist, y, ny)
        good = (pdf > 0) & np.any(Le > 0, axis=1)
        if not np.any(good):
            continue
        lanes, wi, dist, pdf, Le = lanes[good], wi[good], dist[good], pdf[good], Le[good]
        psel = psel[good]
        fc, pb = v.evalf(wi, lanes)
        pl = psel * pdf
        if mats.kind[src.mat] == kinds.SPOT:
            w = np.ones(len(lanes))
            Le = Le * spot_factor(mats, src.mat, dist, src.flen)[:, None]
        else:
            w = mis(pl, pb)
        c = fc * (w / pl)[:, None]
        keep = np.any(c * Le > 0, axis=1)
        if np.any(keep):
            reqs.append(_request(lanes, wi, dist, c, Le, mats.kind[src.mat] == kinds.GLOW,
                                 src.surf, i, keep))
    return reqs


def _sun_requests(v) -> list:
    """Shadow-ray requests towards directions in the cones of the distant light sources."""
    lights, m = v.ctx.lights, v.m
    dist_set = lights.distant
    reqs = []
    for j, s in enumerate(lights.suns):
        u1, u2 = pair(v.keys, np.arange(m), Dim.SUN, j, v.qmc)
        axis = np.broadcast_to(dist_set.dirs[s], (m, 3)).copy()
        wi = uniform_cone(axis, np.full(m, dist_set.cosh[s]), u1, u2)
        src = dist_set.which(wi)
        Le = dist_set.emission(wi, v.P, np.where(src == s, s, -1))
        lanes = np.arange(m)
        fc, pb = v.evalf(wi, lanes)
        pl = np.full(m, 1.0 / dist_set.omega[s])
        c = fc * (mis(pl, pb) / pl)[:, None]
        keep = np.any(c * Le > 0, axis=1)
        if np.any(keep):
            reqs.append(_request(lanes, wi, np.inf, c, Le, False, -1, -2 - s, keep))
    return reqs


def _virtual_suns(v, out) -> None:
    """The sun seen in planar mirrors and through prisms (virtual sources), added to out:
    counted here only (a scattered ray reaching the sun by that surface after a diffuse
    event adds nothing)."""
    ctx, P = v.ctx, v.P
    mats, lights = ctx.mats, ctx.lights
    dist_set = lights.distant
    for j, vs in enumerate(lights.virtual):
        lanes = np.flatnonzero(vs.usable(P))
        if len(lanes) == 0:
            continue
        u1, u2 = pair(v.keys, lanes, Dim.VIRTUAL_SUN, j, v.qmc)
        axis = np.broadcast_to(vs.dir, (len(lanes), 3)).copy()
        cone = dist_set.cosh[vs.sun] if getattr(vs, "spread", None) is None else vs.spread
        wi = uniform_cone(axis, np.full(len(lanes), cone), u1, u2)
        fc, _ = v.evalf(wi, lanes)
        keep = np.any(fc > 0, axis=1)
        if not np.any(keep):
            continue
        lanes, wi, fc = lanes[keep], wi[keep], fc[keep]
        org = offset_origins(P[lanes], v.Ng[lanes], v.eps[lanes], wi)
        T1, Pm, Nm, ok = reach(ctx.geom, mats, org, wi, vs.surfs)
        if not np.any(ok):
            continue
        lanes, wi, fc, T1, Pm, Nm = lanes[ok], wi[ok], fc[ok], T1[ok], Pm[ok], Nm[ok]
        tm = np.einsum("ij,ij->i", Pm - P[lanes], wi)
        wr, coef = vs.bounce(mats, dist_set.dirs[vs.sun], wi, Pm, Nm, tm)
        src = dist_set.which(wr)
        Le = dist_set.emission(wr, Pm, np.where(src == vs.sun, vs.sun, -1))
        c = fc * Le * T1 * coef * (2 * np.pi * (1 - cone))  # / the cone's density
        good = np.any(c > 0, axis=1)
        if np.any(good):
            o2 = offset_origins(Pm[good], Nm[good], ctx.geom.eps_at(Pm[good]), wr[good])
            T2 = transmit(ctx.geom, mats, o2, wr[good], np.full(good.sum(), np.inf),
                          np.zeros(good.sum(), bool))
            np.add.at(out, lanes[good], c[good] * T2)


def _sky_requests(v) -> list:
    """Shadow-ray requests towards the glowing sky: its tabulated map mixed with the window
    portals."""
    lights, m, P, Ng = v.ctx.lights, v.m, v.P, v.Ng
    dist_set = lights.distant
    u0 = uniform(v.keys, Dim.SKY, 0, 0)
    u1 = uniform(v.keys, Dim.SKY, 0, 1)
    u2, u3 = pair(v.keys, np.arange(m), Dim.SKY, 0, v.qmc, comp=2)
    wi = lights.sky.sample(u1, u2, u3)
    if lights.portals is not None:
        use_p = u0 < lights.q_portal
        if np.any(use_p):
            if v.full:  # sensors and first camera hits: projected-solid-angle portals
                wi[use_p] = lights.portals.sample_mixed(
                    P[use_p], Ng[use_p], u2[use_p], u3[use_p],
                    uniform(v.keys[use_p], Dim.SKY, 0, 4))
            else:
                wi[use_p] = lights.portals.sample(P[use_p], u2[use_p], u3[use_p])
    src = dist_set.which(wi)
    isglow = np.isin(src, dist_set.glow_idx)
    src = np.where(isglow & (dist_set.maxrad[np.maximum(src, 0)] >= 0), src, -1)
    Le = dist_set.emission(wi, P, src)
    lanes = np.arange(m)
    good = np.any(Le > 0, axis=1)
    if not np.any(good):
        return []
    lanes, wi, Le = lanes[good], wi[good], Le[good]
    # MIS weights with the portals' solid-angle density (the one scattered rays use), the
    # estimate divided by the density the directions were drawn with
    pl = lights.sky_pdf(P[lanes], wi)
    pa = lights.sky_pdf(P[lanes], wi, Ng[lanes]) if v.full else pl
    fc, pb = v.evalf(wi, lanes)
    ok = (pl > 0) & (pa > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = mis(pl, pb)
        c = np.where(ok[:, None], fc * (w / np.where(ok, pa, 1.0))[:, None], 0.0)
    keep = np.any(c * Le > 0, axis=1)
    if not np.any(keep):
        return []
    return [_request(lanes, wi, np.inf, c, Le, True, -1, -1, keep)]


def _trace_requests(v, reqs, anti, out) -> None:
    """Trace the shadow rays of every request at once and add what arrives to out."""
    ctx, P = v.ctx, v.P
    lights, mats = ctx.lights, ctx.mats
    lanes, wi, tmax, c, Le, glow, target, tag = (np.concatenate([r[k] for r in reqs])
                                                 for k in range(8))
    org = offset_origins(P[lanes], v.Ng[lanes], v.eps[lanes], wi)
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
