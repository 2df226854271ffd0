"""Next-event estimation of local light sources seen in planar mirrors (virtual sources).

For a point x in front of a mirror, a point y on the source is sampled from x's mirror
image x' (the reflected path x -> mirror -> y has the length and the solid angle of the
straight one x' -> y); the shadow ray from x along the reflected direction must reach that
mirror first, and from the mirror point the source. The light is counted here only: a
scattered path reaching the source by that mirror right after a diffuse event adds nothing
(``daylum.trace.emission.emitter_hits``), as in Radiance.

Through a planar prism (``daylum.lights.virtual_prism.PrismLocal``) the source is sampled
from the pre-image x* of x under the rigid motion that makes the virtual source; the shadow
ray from x must reach the prism, where the function (DxA.. aimed at the source) gives the
direction in which a second ray must reach the source; its coefficient multiplies the light.
A scattered path redirected by that prism right after a diffuse event, in a direction that
points into the virtual source, adds nothing when it reaches the source (its tag ``vm``,
``daylum.lights.virtual_prism.path_tag``); other paths through the prism keep their light.
"""

from __future__ import annotations

import numpy as np

from daylum.core.rng import Dim, pair, uniform
from daylum.geometry.hits import offset_origins
from daylum.lights.local import local_emission, spot_factor
from daylum.lights.virtual_prism import PrismLocal
from daylum.materials import kinds
from daylum.trace.shadow import reach, transmit

#: up to this many (mirror, source) pairs are each sampled at every vertex; with more, one
#: pair is chosen per vertex (uniformly) and its estimate divided by the choice probability
ALL_PAIRS = 8


def virtual_local_nee(ctx, P, Ng, eps, keys, evalf, qmc, out) -> None:
    """Add (in place, ``out`` (m, 3)) the light of local sources through planar mirrors."""
    lights, mats, geom = ctx.lights, ctx.mats, ctx.geom
    vl = getattr(lights, "virtual_local", ())
    if not vl:
        return
    m = len(P)
    K = len(vl)
    if K <= ALL_PAIRS:
        plan = [(j, np.arange(m), 1.0) for j in range(K)]
    else:
        pick = np.minimum((uniform(keys, Dim.VIRTUAL_LOCAL_PICK) * K).astype(int), K - 1)
        plan = [(j, np.flatnonzero(pick == j), float(K)) for j in np.unique(pick)]
    for j, lanes, inv_p in plan:
        v = vl[j]
        lanes = lanes[v.usable(P[lanes])]
        if len(lanes) == 0:
            continue
        src = lights.local[v.src]
        u1, u2 = pair(keys, lanes, Dim.VIRTUAL_LOCAL, j, qmc)
        u3 = uniform(keys[lanes], Dim.VIRTUAL_LOCAL, j, 2)
        if isinstance(v, PrismLocal):
            _through_prism(ctx, v, src, lanes, inv_p, P, Ng, eps, (u1, u2, u3), evalf, out)
            continue
        wr, dist, pdf, y, ny = src.sample(v.image(P[lanes]), u1, u2, u3)
        Le = local_emission(mats, src, wr, dist, y, ny)
        good = (pdf > 0) & np.any(Le > 0, axis=1) & v.usable(y)
        if not np.any(good):
            continue
        lanes, wr, dist, pdf, Le = lanes[good], wr[good], dist[good], pdf[good], Le[good]
        wi = v.reflect(wr)
        fc, _ = evalf(wi, lanes)
        ok = np.any(fc > 0, axis=1)
        if not np.any(ok):
            continue
        lanes, wr, wi, dist, pdf, Le, fc = (a[ok] for a in (lanes, wr, wi, dist, pdf, Le, fc))
        org = offset_origins(P[lanes], Ng[lanes], eps[lanes], wi)
        T1, Pm, Nm, hit = reach(geom, mats, org, wi, v.surfs)
        if not np.any(hit):
            continue
        lanes, wr, wi, dist, pdf, Le, fc, T1, Pm, Nm = (
            a[hit] for a in (lanes, wr, wi, dist, pdf, Le, fc, T1, Pm, Nm))
        if mats.kind[src.mat] == kinds.SPOT:
            Le = Le * spot_factor(mats, src.mat, dist, src.flen)[:, None]
        c = fc * Le * T1 * mats.color[v.mat] * (inv_p / pdf)[:, None]
        t1 = np.einsum("ij,ij->i", Pm - P[lanes], wi)
        o2 = offset_origins(Pm, Nm, geom.eps_at(Pm), wr)
        rem = dist - t1 - np.einsum("ij,ij->i", o2 - Pm, wr)
        T2 = transmit(geom, mats, o2, wr, rem, np.zeros(len(lanes), bool),
                      np.full(len(lanes), src.surf), getattr(ctx, "anti_sub", None))
        np.add.at(out, lanes, c * T2)


def _through_prism(ctx, v, src, lanes, inv_p, P, Ng, eps, u, evalf, out) -> None:
    """Add the light of local source ``src`` through prism virtual source v (PrismLocal) at
    the points P[lanes]: sampled from their pre-images, redirected where the shadow ray
    meets the prism, found where the redirected ray meets the source."""
    mats, geom = ctx.mats, ctx.geom
    ws, dist, pdf, y, ny = src.sample(v.preimage(P[lanes]), *u)
    wi = v.forward(ws)
    good = (pdf > 0) & (np.einsum("ij,ij->i", ws, ny) < 0) & v.behind(P[lanes] + dist[:, None] * wi)
    if not np.any(good):
        return
    lanes, wi, dist, pdf = lanes[good], wi[good], dist[good], pdf[good]
    fc, _ = evalf(wi, lanes)
    ok = np.any(fc > 0, axis=1)
    if not np.any(ok):
        return
    lanes, wi, dist, pdf, fc = lanes[ok], wi[ok], dist[ok], pdf[ok], fc[ok]
    org = offset_origins(P[lanes], Ng[lanes], eps[lanes], wi)
    T1, Pm, Nm, hit = reach(geom, mats, org, wi, v.surfs)
    if not np.any(hit):
        return
    lanes, wi, dist, pdf, fc, T1, Pm, Nm = (
        a[hit] for a in (lanes, wi, dist, pdf, fc, T1, Pm, Nm))
    coef, d2 = v.bounce(Pm, wi, Nm, np.einsum("ij,ij->i", Pm - P[lanes], wi))
    ok = coef > 0
    if not np.any(ok):
        return
    lanes, dist, pdf, fc, T1, Pm, Nm, coef, d2 = (
        a[ok] for a in (lanes, dist, pdf, fc, T1, Pm, Nm, coef, d2))
    o2 = offset_origins(Pm, Nm, geom.eps_at(Pm), d2)
    T2, Y, NY, at = reach(geom, mats, o2, d2, src.surf)
    if not np.any(at):
        return
    lanes, dist, pdf, fc, T1, T2, Pm, coef, d2, Y, NY = (
        a[at] for a in (lanes, dist, pdf, fc, T1, T2, Pm, coef, d2, Y, NY))
    Le = local_emission(mats, src, d2, np.linalg.norm(Y - Pm, axis=1), Y, NY)
    if mats.kind[src.mat] == kinds.SPOT:
        Le = Le * spot_factor(mats, src.mat, dist, src.flen)[:, None]
    c = fc * Le * T1 * T2 * (coef * inv_p / pdf)[:, None]
    np.add.at(out, lanes, c)
