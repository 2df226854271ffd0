"""Radiance's mist: the boundary of a participating medium (fog, smoke, a light beam's haze).

``mod mist id  N src1 .. srcN  0  0..7 [rext gext bext [ralb galb balb [g]]]``. Rays and shadow
rays pass a mist surface unchanged; inside the volume it encloses (entered through its front,
left through its back) light is attenuated by exp(-ext d) per channel over a distance d, and
the light sources named (by their surface identifiers, e.g. a spotlight's ring or the sun's
``source``) scatter into every ray travelling inside: single scattering with scattering
coefficient albedo * ext and the Henyey-Greenstein phase function of eccentricity g (> 0:
forward). As in Radiance, a mist that names no source only attenuates, a name that is no
surface is ignored (``daylum check`` warns), the albedo defaults to 0 and g to 0.

The real arguments are read as Radiance's m_mist.c reads them: 0 to 7 of them, the
extinction from the first three when there are at least 3, the albedo from the next three
when there are at least 6, g from the seventh; a count in between (1, 2, 4, 5) leaves the
incomplete group unset. A mist with fewer than 3 (Radiance's way of naming sources inside an
enclosing mist) has no extinction and scatters nothing on its own; inside another mist its
sources scatter too, with the enclosing extinction, albedo and g (``source_only``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from daylum.core.sampling import dot
from daylum.errors import SceneError
from daylum.geometry.hits import continue_origins
from daylum.materials import kinds
from daylum.materials.families import Passing


@dataclass(frozen=True)
class Mist:
    """One mist medium: ext (3,) extinction per unit length, albedo (3,), g, and the
    identifiers of the sources it scatters."""

    ext: np.ndarray
    albedo: np.ndarray
    g: float
    sources: tuple[str, ...]
    #: no extinction and no albedo of its own (fewer than 6 real arguments, extinction 0):
    #: inside another mist it only adds its sources to the enclosing medium (Radiance's
    #: light-beam cones); alone it is inert
    source_only: bool = False

    @property
    def scatter(self) -> np.ndarray:
        """(3,) scattering coefficient per unit length."""
        return self.ext * self.albedo


def compile_params(mod) -> Mist:
    p = mod.prim
    r = [float(x) for x in p.rargs]
    if len(r) > 7:
        raise SceneError(f"mist '{p.id}' takes at most 7 real arguments, got {len(r)}",
                         p.file, p.line)
    ext = np.array(r[:3]) if len(r) >= 3 else np.zeros(3)
    if np.any(ext < 0):
        raise SceneError(f"mist '{p.id}' has a negative extinction coefficient", p.file, p.line)
    alb = np.array(r[3:6]) if len(r) >= 6 else np.zeros(3)
    g = r[6] if len(r) == 7 else 0.0
    if not -1 < g < 1:
        raise SceneError(f"mist '{p.id}': eccentricity {g:g} must lie between -1 and 1",
                         p.file, p.line)
    return Mist(ext, np.clip(alb, 0.0, 1.0), g, tuple(p.sargs),
                source_only=len(r) < 6 and not np.any(ext > 0))


def phase(g: float, cos: np.ndarray) -> np.ndarray:
    """Henyey-Greenstein phase function (per steradian) at scattering-angle cosines cos (the
    light's direction of travel before and after)."""
    d = 1.0 + g * g - 2.0 * g * cos
    return (1.0 - g * g) / (4.0 * np.pi * d * np.sqrt(d))


#: surfaces a probe passes on its way to the next mist surface
MAX_PROBE = 48


def extinction_mists(mats) -> np.ndarray:
    """(materials,) bool: mist materials that are a medium of their own (not source-only)."""
    cache = mats.__dict__.get("_ext_mists")
    if cache is None:
        cache = np.zeros(len(mats.kind), bool)
        for mid, mist in mats.mists.items():
            cache[mid] = not mist.source_only
        mats.__dict__["_ext_mists"] = cache
    return cache


def source_bits(mats) -> dict:
    """{mist material id: bit} of the source-only mists (at most 62)."""
    cache = mats.__dict__.get("_src_bits")
    if cache is None:
        ids = sorted(mid for mid, mist in mats.mists.items() if mist.source_only)
        cache = {mid: k for k, mid in enumerate(ids[:62])}
        mats.__dict__["_src_bits"] = cache
    return cache


def next_crossing(geom, mats, org, D):
    """The first mist surface along straight lines org, D (n, 3), through everything else
    (source-only mists included): (mist material id (n,) or -1, leaving (n,) bool: met from
    its back)."""
    n = len(org)
    mid = np.full(n, -1)
    leaving = np.zeros(n, bool)
    live = np.arange(n)
    o = np.array(org, float)
    for _ in range(MAX_PROBE):
        if len(live) == 0:
            break
        h = geom.intersect(o[live], D[live])
        m = np.where(h.hit, mats.surf_mat[np.maximum(h.surf, 0)], 0)
        is_mist = h.hit & extinction_mists(mats)[m]
        li = live[is_mist]
        mid[li] = m[is_mist]
        leaving[li] = dot(D[li], h.N[is_mist]) > 0
        on = h.hit & ~is_mist
        lo = live[on]
        o[lo], _ = continue_origins(h.P[on], h.N[on], h.eps[on], D[lo])
        live = lo
    return mid, leaving


class _Mist(Passing):
    """The boundary of a participating medium: rays pass it (``daylum.trace.medium``)."""

    name, kind = "mist", kinds.MIST

    def compile(self, builder, mod) -> dict:
        return {"mist": compile_params(mod)}


FAMILY = _Mist()
