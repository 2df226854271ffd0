"""Radiance's glass: a thin pane with multiple internal reflections, no refraction offset.

Arguments are the transmissivities (rtn gtn btn: single-pass transmittance at normal incidence,
Radiance's convention, e.g. 0.96 for clear 88 % glass) and an optional index (default 1.52).
At incidence cosine c the refracted cosine is c2 = sqrt(1 - (1 - c^2)/n^2), the pass
transmittance d = tn^(1/c2), and per polarisation (Fresnel r_s, r_p) transmission
(1-r)^2 d / (1 - r^2 d^2) and reflection r (1 + (1-2r) d^2) / (1 - r^2 d^2), averaged.
"""

from __future__ import annotations

import numpy as np

from daylum.core.rng import Dim, uniform
from daylum.core.sampling import dot, reflect
from daylum.core.units import RGB_Y_WEIGHTS as LUM
from daylum.errors import SceneError
from daylum.geometry.hits import offset_origins
from daylum.materials import kinds
from daylum.materials.families import SPECULAR, Family
from daylum.materials.resolve import material_colours

RINDEX = 1.52


def compile_params(mod) -> dict:
    """color (3,) transmissivity and index n of one glass modifier."""
    p = mod.prim
    if len(p.rargs) not in (3, 4):
        raise SceneError(f"glass '{p.id}' needs 3 or 4 real arguments, got {len(p.rargs)}",
                         p.file, p.line)
    n = float(p.rargs[3]) if len(p.rargs) == 4 else RINDEX
    return {"color": np.array(p.rargs[:3], float), "index": n}


def coefficients(color: np.ndarray, index: np.ndarray, cosi: np.ndarray):
    """Transmission and reflection (n, 3) of glass panes for incidence cosines cosi (n,) > 0."""
    c = np.clip(np.abs(cosi), 1e-6, 1.0)[:, None]
    n = index[:, None]
    cos2 = np.sqrt((1.0 - 1.0 / (n * n)) + c * c / (n * n))
    d = np.power(np.clip(color, 0.0, 1.0), 1.0 / cos2)
    r_e = ((c - n * cos2) / (c + n * cos2)) ** 2
    r_m = ((1.0 / c - n / cos2) / (1.0 / c + n / cos2)) ** 2
    trans = 0.5 * (1 - r_e) ** 2 * d / (1 - r_e * r_e * d * d)
    trans += 0.5 * (1 - r_m) ** 2 * d / (1 - r_m * r_m * d * d)
    refl = 0.5 * r_e * (1 + (1 - 2 * r_e) * d * d) / (1 - r_e * r_e * d * d)
    refl += 0.5 * r_m * (1 + (1 - 2 * r_m) * d * d) / (1 - r_m * r_m * d * d)
    return trans, refl


#: A camera ray is split at glass (both the reflected and the transmitted ray traced, as
#: rpict does) at most this many times; later glass hits pick one branch at random.
MAX_GLASS_SPLITS = 3


class _Glass(Family):
    """Transmitted straight through or reflected, one of them at random in proportion to
    their luminance; a camera ray that has not scattered yet is split instead (the reflected
    ray becomes a new lane, the lane itself goes on transmitted, each with its exact weight),
    so that what is seen through and in a window is not a coin toss per sample (the sky
    behind glass comes out as exact as rpict's)."""

    name, kind, event = "glass", kinds.GLASS, SPECULAR

    def compile(self, builder, mod) -> dict:
        return compile_params(mod)

    def shade(self, b, i) -> None:
        S, H, m, new = b.S, b.H, b.m, b.new
        mats = b.ctx.mats
        D = S.d[i]
        T, R = coefficients(mats.color[m[i]], mats.index[m[i]], dot(D, H.N[i]))
        # as rtrace: patterns colour the transmission only
        T = T * material_colours(mats, m[i], H.P[i], D, H.N[i], H.t[i], H.surf[i])
        lt, lr = T @ LUM, R @ LUM
        pt = np.where(lt + lr > 0, lt / np.maximum(lt + lr, 1e-300), 0.0)
        tr = uniform(S.vkey[i], Dim.GLASS) < pt
        split = np.zeros(len(i), bool)
        if S.splits is not None:
            split = S.primary[i] & (S.splits[i] < MAX_GLASS_SPLITS) & (lt > 0) & (lr > 0)
            tr = tr | split
        d = np.where(tr[:, None], D, reflect(D, H.N[i]))
        w = np.where(tr[:, None], T / np.maximum(pt, 1e-300)[:, None],
                     R / np.maximum(1 - pt, 1e-300)[:, None])
        w[split] = T[split]
        if np.any(split):
            j = i[split]
            extra = new.take(j)
            dr = reflect(D[split], H.N[j])
            extra.beta = S.beta[j] * R[split]
            extra.d = dr
            extra.o = offset_origins(H.P[j], H.N[j], H.eps[j], dr)
            extra.delta[:] = True
            extra.vm[:] = -2
            extra.prev = H.P[j].copy()
            extra.splits = S.splits[j] + 1
            new.splits[j] = S.splits[j] + 1
            b.spawn.append(extra)
        b.go_on(i, d, S.beta[i] * w)
        # transmission is straight through: the MIS state of the last vertex stays valid
        refl = i[~tr]
        new.delta[refl] = True
        new.vm[refl] = -2
        new.prev[refl] = H.P[refl]

    def shadow_pass(self, mats, m, D, N, P, t, colours):
        # patterns colour the transmission for shadow rays too (as in rtrace)
        tr, _ = coefficients(mats.color[m], mats.index[m], dot(D, N))
        return tr * colours(np.arange(len(m)), N)

    def see_through(self, mats, m: int) -> bool:
        return True


FAMILY = _Glass()
