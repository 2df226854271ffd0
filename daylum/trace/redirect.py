"""Rays that hit a prism1/prism2/direct1 surface go on in the redirected direction.

Radiance adds the light of both redirections of a prism2 (each times its coefficient); a
path tracer follows one, chosen with probability proportional to its coefficient, and
carries the sum of the coefficients as its weight (unbiased, the same mean). Ordinary rays
see DxA = DyA = DzA = 0 (``daylum.materials.prism``). The event is specular: right after a
diffuse or glossy event the path remembers the surface, redirection and the side of the
plane the diffuse point lies on (state ``vm``, ``daylum.lights.virtual.side_key``), so that
the sun reached through it, already counted by a virtual sun usable on that side
(``daylum.lights.virtual``), is not counted again; and likewise a local source when the
arriving direction points into its virtual source (``daylum.lights.virtual_prism``).
"""

from __future__ import annotations

import numpy as np

from daylum.core.rng import Dim, uniform
from daylum.geometry.hits import offset_origins


def shade_prism(ctx, S, H, m, i, newS, keep, out, bounces):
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
                c, d, _ = pr.redirect(k, H.P[j], S.d[j], H.N[j], H.t[j], frame=frame)
                coefs[sel, k] = c
                dirs[sel, k] = d
    tot = coefs.sum(axis=1)
    u = uniform(S.vkey[i], Dim.REDIRECT)
    k = (u * tot >= coefs[:, 0]).astype(int)
    d = dirs[np.arange(len(i)), k]
    ok = tot > 0
    newS.beta[i] = S.beta[i] * tot[:, None]
    newS.d[i] = np.where(ok[:, None], d, S.d[i])
    newS.o[i] = offset_origins(H.P[i], H.N[i], H.eps[i], newS.d[i])
    # one redirection after a diffuse/glossy event: tagged with the key of this surface,
    # redirection and the side of its plane the diffuse point (S.prev) lies on (a virtual
    # sun usable on that side has that key and counts the sun reached this way), and with
    # the number of a local source's virtual source the arriving direction points into
    # (which counts that source reached this way); elsewhere the path alone carries it
    side = np.einsum("ij,ij->i", S.prev[i] - H.P[i], H.N[i])
    key = surf + k * nsurf + np.where(side > 0, 2 * nsurf, 0)
    single = ~S.delta[i] & (S.vm[i] == -1)
    tag = np.full(len(i), -2)
    if np.any(single):
        js = np.flatnonzero(single)
        tag[js] = key[js]
        if getattr(ctx.lights, "virtual_local", None):
            from daylum.lights.virtual_prism import path_tag

            tag[js] = path_tag(ctx, S.prev[i[js]], S.d[i[js]], key[js])
    newS.vm[i] = tag
    newS.delta[i] = True
    newS.prev[i] = H.P[i]
    keep[i] = ok
