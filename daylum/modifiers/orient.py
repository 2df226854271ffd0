"""Orientation of the anisotropic materials (plastic2, metal2, trans2) from expressions.

``ux uy uz funcfile transform``: the u direction of the highlight is evaluated per lane in
the material's coordinates (ray variables available) and taken to world coordinates; the
tracer projects it into the surface plane (``daylum.materials.ward.Lobes``).
"""

from __future__ import annotations

import numpy as np

from daylum.modifiers.base import cal_program, rargs, ray_env, to_local, transform, vector_to_world
from daylum.modifiers.data import guarded


class Orientation:
    """The ux uy uz expressions of one anisotropic material, compiled."""

    def __init__(self, mod):
        p = mod.prim
        self.mod = mod
        path = mod.files[0] if getattr(mod, "files", ()) and mod.files[0] is not None \
            else p.sargs[3]
        self.prog = cal_program(mod, path)
        self.evals = [self.prog.evaluator(e) for e in p.sargs[:3]]
        self.xf = transform(mod, 4)
        self.rargs = rargs(mod)

    def directions(self, P, D, N, T) -> np.ndarray:
        """u directions (k, 3), world coordinates, at hits P with rays D and normals N."""

        loc = to_local(ray_env(P, D, N, T), self.xf)
        k = len(D)
        u = np.column_stack([np.broadcast_to(guarded(self.mod, ev, loc, self.rargs), (k,))
                             for ev in self.evals])
        return vector_to_world(u, self.xf)


def needs_orientation(mod) -> bool:
    """True when ux uy uz are not plain numbers or a transform follows the function file."""
    p = mod.prim
    if len(p.sargs) > 4:
        return True
    try:
        [float(x) for x in p.sargs[:3]]
    except ValueError:
        return True
    return False


def orient_dirs(mats, mm, i, H, D, n, udir):
    """Per-lane u directions (k, 3) for materials mm at hits i (constant ones kept)."""
    out = np.array(mats.udir[mm], float) if udir is None else np.array(udir, float)
    for mid in np.unique(mm):
        o = mats.orients.get(mid)
        if o is None:
            continue
        sel = np.flatnonzero(mm == mid)
        j = i[sel]
        out[sel] = o.directions(H.P[j], D[sel], n[sel], H.t[j])
    return out
