"""Rays that hit a prism1/prism2/direct1 surface go on in the redirected direction.

Radiance adds the light of both redirections of a prism2 (each times its coefficient); a
path tracer follows one, chosen with probability proportional to its coefficient, and
carries the sum of the coefficients as its weight (unbiased, the same mean). Ordinary rays
see DxA = DyA = DzA = 0 (``daylum.materials.prism``). The event is specular: after a diffuse
or glossy event at a point its virtual sun lights, the path remembers the surface and
redirection (state ``vm``, the virtual source key) so that the sun reached through it,
already counted by that virtual source (``daylum.lights.virtual``), is not counted again.
"""

from __future__ import annotations

import numpy as np

from daylum.geometry.hits import offset_origins
from daylum.trace.rng import uniform

#: random dimension (within a segment) of the choice between two redirections
DIM_CHOICE = 3004


def shade_prism(ctx, S, H, m, i, newS, keep, out, bounces, dims):
    """Redirect the lanes i (hits H, materials m) of state S into newS; keep marks survivors."""
    mats = ctx.mats
    nsurf = len(ctx.geom.surfaces)
    mm = m[i]
    surf = H.surf[i]
    si = getattr(mats, "surf_inst", None)
    fidx = si[surf] if si is not None else np.full(len(i), -1)
    coefs = np.zeros((len(i), 2))
    dirs = np.zeros((len(i), 2, 3))
    for mid in np.unique(mm):
        pr = mats.prisms[int(mid)]
        for f in np.unique(fidx[mm == mid]):
            sel = np.flatnonzero((mm == mid) & (fidx == f))
            j = i[sel]
            frame = mats.inst_frames[f] if f >= 0 else None
            for k in range(pr.nredirect):
                c, d, _ = pr.redirect(k, H.P[j], S["d"][j], H.N[j], H.t[j], frame=frame)
                coefs[sel, k] = c
                dirs[sel, k] = d
    tot = coefs.sum(axis=1)
    u = uniform(S["key"][i], S["seg"][i] * dims + DIM_CHOICE)
    k = (u * tot >= coefs[:, 0]).astype(int)
    d = dirs[np.arange(len(i)), k]
    ok = tot > 0
    newS["beta"][i] = S["beta"][i] * tot[:, None]
    newS["d"][i] = np.where(ok[:, None], d, S["d"][i])
    newS["o"][i] = offset_origins(H.P[i], H.N[i], H.eps[i], newS["d"][i])
    # tagged only where a virtual sun of this surface and redirection lights the last diffuse
    # point (S["prev"]): elsewhere the path alone carries the redirected sun
    key = surf + k * nsurf
    single = ~S["delta"][i] & (S["vm"][i] == -1)
    covered = np.zeros(len(i), bool)
    for v in ctx.lights.virtual:
        if v.prism is not None:
            at = single & np.isin(key, v.keys)
            if np.any(at):
                covered[at] |= v.usable(S["prev"][i[at]])
    newS["vm"][i] = np.where(single & covered, key, -2)
    newS["delta"][i] = True
    newS["prev"][i] = H.P[i]
    keep[i] = ok
