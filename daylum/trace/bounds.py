"""What a Monte Carlo figure cannot see: light that no path found and nothing bounds.

A glow with maxrad 0 is never sampled directly (it lights the scene only when a path happens
to hit it). A sensor whose paths all missed a small one reports ``0 lux, stderr 0``, a claim
of certainty the estimate does not have. For such sensors (every batch the same) the error
becomes an upper bound of what the missed glow could add: with N cosine-weighted paths and
none hitting it, the chance of a hit is below 3/N at 95 % confidence ("rule of three"), so
the missed irradiance is below pi * L_max * 3 / N, with L_max the brightest such glow.
"""

from __future__ import annotations

import math

import numpy as np

from daylum.core.units import rgb_to_lux
from daylum.scene.model import material_of


def unsampled_glow_luminance(scene) -> float:
    """The largest radiance (in lux units, 179 * luminous weights) of glows with maxrad 0 on
    local surfaces of ``scene`` and its instances (0.0 if there is none)."""

    best, seen, todo = 0.0, set(), [scene]
    while todo:
        sc = todo.pop()
        if id(sc) in seen:
            continue
        seen.add(id(sc))
        todo.extend(i.scene for i in getattr(sc, "instances", ()))
        if not any(m.type == "glow" and len(m.prim.rargs) == 4 and m.prim.rargs[3] == 0
                   for m in sc.modifiers):
            continue  # the common case: no such glow, no walk over the surfaces
        for s in sc.surfaces:
            if s.prim.type == "source":
                continue  # distant sources (sky, sun) are sampled from their own map
            m = material_of(s.modifier)
            if m is not None and m.type == "glow" and len(m.prim.rargs) == 4 \
                    and m.prim.rargs[3] == 0:
                best = max(best, float(rgb_to_lux(np.asarray(m.prim.rargs[:3], float))))
    return best


def bound_unseen(scene, lux_stderr: np.ndarray, paths: np.ndarray) -> tuple[np.ndarray, int]:
    """``lux_stderr`` (n,) with zero errors raised to the bound of the module docstring.

    paths : (n,) paths traced per sensor. Returns the new errors and how many were raised.
    """
    lmax = unsampled_glow_luminance(scene)
    zero = (lux_stderr == 0) & (paths > 0)
    if lmax <= 0 or not zero.any():
        return lux_stderr, 0
    out = np.array(lux_stderr, dtype=float)
    out[zero] = math.pi * lmax * 3.0 / paths[zero]
    return out, int(zero.sum())
