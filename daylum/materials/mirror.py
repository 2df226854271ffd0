"""Radiance's mirror: specular reflection with a colour; an optional alternate material.

With an alternate material the mirror reflects only the light of sources (through virtual
sources, see ``daylum.lights.virtual``) and every other ray sees the alternate material: the
way a light shelf carries the sun while looking diffuse.
"""

from __future__ import annotations

import numpy as np

from daylum.core.sampling import dot, reflect
from daylum.errors import SceneError
from daylum.materials import kinds
from daylum.materials.families import SPECULAR, Family
from daylum.materials.resolve import pattern_and_normal


def compile_params(mod) -> dict:
    """color (3,) of one mirror modifier."""
    p = mod.prim
    if len(p.rargs) != 3:
        raise SceneError(f"mirror '{p.id}' needs 3 real arguments, got {len(p.rargs)}",
                         p.file, p.line)
    return {"color": np.array(p.rargs, float)}


class _Mirror(Family):
    name, kind, event = "mirror", kinds.MIRROR, SPECULAR

    def compile(self, builder, mod) -> dict:
        row = compile_params(mod)
        refs = getattr(mod, "refs", ()) or ()
        has_alt = len(mod.prim.sargs) >= 1
        row["alt"] = (builder.add(refs[0]) if refs and refs[0] is not None else 0) \
            if has_alt else -1
        return row

    def shade(self, b, i) -> None:
        S, H, m, new = b.S, b.H, b.m, b.new
        mats = b.ctx.mats
        i = i[dot(S.d[i], H.N[i]) < 0]  # as in Radiance, the back of a mirror is black
        mult, nrm = pattern_and_normal(mats, m, i, H, S.d[i], H.N[i])
        # one mirror reflection after a diffuse/glossy event: the sun behind it is a virtual
        # source (``daylum.lights.virtual``)
        single = ~S.delta[i] & (S.vm[i] == -1)
        new.vm[i] = np.where(single, H.surf[i], -2)
        b.go_on(i, reflect(S.d[i], nrm), S.beta[i] * (mats.color[m[i]] * mult))
        new.delta[i] = True
        new.prev[i] = H.P[i]


FAMILY = _Mirror()
