"""Local (surface) light sources: polygons and meshes (area or solid angle), rings (area),
spheres (cone of directions), cones, cups, cylinders, tubes and bubbles (``quadric``).

Each source is one surface whose material is light, spotlight, illum, or glow with maxrad > 0;
an instanced surface is one source per placed copy, in world coordinates, with its spotlight
direction and glow radius transformed as ``xform`` would write them (direction rotated and
scaled, so the focal distance scales; maxrad scaled). Sampling returns, for points x, a
direction to a point y on the source, the distance, the solid-angle pdf and the geometric data
needed for emission (y and the source's front normal at y).
"""

from __future__ import annotations

import numpy as np

from daylum.core.sampling import dot
from daylum.lights.shapes import SHAPES
from daylum.materials import kinds
from daylum.materials.resolve import chain_colour

#: the shapes a local light source can have
SAMPLEABLE = tuple(SHAPES)


class LocalSource:
    """One emitting surface prepared for sampling.

    surf : geometry surface index; mat : material id; kind : primitive type; area : m^2;
    aim (3,) unit spotlight axis, flen its focal distance, maxrad the glow radius (world);
    sampler : its shape's sampler (``daylum.lights.shapes``).
    """

    def __init__(self, gs, mat: int, mats=None):
        self.surf = gs.index
        self.mat = mat
        self.kind = gs.kind
        shape = gs.shape if hasattr(gs, "shape") else gs.local
        self.shape = shape
        self.area = float(shape.area)
        self._world_params(gs, mats)
        self.sampler = SHAPES[self.kind](self.kind, shape, self, mats)

    def _world_params(self, gs, mats) -> None:
        aim, flen, maxrad = np.zeros(3), 0.0, 0.0
        if mats is not None:
            aim = np.asarray(mats.spot_aim[self.mat], float) * float(mats.spot_flen[self.mat])
            maxrad = float(mats.maxrad[self.mat])
        M = getattr(gs, "matrix", None)
        if M is not None:  # as xform writes an instanced file out flat
            aim = np.asarray(M, float)[:3, :3] @ aim
            maxrad *= float(gs.scale)
        flen = float(np.linalg.norm(aim))
        self.aim = aim / flen if flen > 0 else aim
        self.flen = flen
        self.maxrad = maxrad

    def sample(self, x: np.ndarray, u1, u2, u3):
        """Sample the source from points x (n, 3).

        Returns wi (n, 3) unit direction x -> y, dist (n,), pdf (n,) per steradian (0 where
        the sample is useless), y (n, 3), ny (n, 3) outward/front normal at y.
        """
        return self.sampler.sample(x, u1, u2, u3)

    def pdf(self, x: np.ndarray, wi: np.ndarray, dist: np.ndarray, ny: np.ndarray) -> np.ndarray:
        """Solid-angle pdf (n,) of sampling the point at distance dist along wi from x."""
        return self.sampler.pdf(x, wi, dist, ny)


#: a spotlight's direction-vector length is the distance of its focal point behind the surface
SPOT_FOCAL = True


def local_emission(mats, src, wi, dist, y, ny):
    """Radiance (k, 3) leaving source ``src`` at points y towards -wi (0 off the front/cone)."""
    m = src.mat
    k = mats.kind[m]
    Le = np.broadcast_to(mats.color[m], (len(wi), 3)).copy()
    chain = mats.chains[m]
    front = dot(wi, ny) < 0
    f = np.flatnonzero(front)
    if chain and len(f):  # in the instance's coordinates for an instanced emitter
        # only where light leaves: seen edge-on or from behind a source gives none, and its
        # pattern is not evaluated there (source.cal's flatcorr divides by Rdot = 0)
        Le[f] *= chain_colour(mats, chain, np.full(len(f), src.surf), y[f], wi[f], ny[f],
                              dist[f])
    ok = front
    # the axis of this source in world coordinates (an instanced copy's own); a glow with
    # maxrad > 0 is sampled at any distance (maxrad is Radiance's shadow-test radius: its
    # light beyond it still arrives, through interreflection there)
    if k == kinds.SPOT:
        ok = ok & (-(wi @ src.aim) >= mats.spot_cos[m])
    return np.where(ok[:, None], Le, 0.0)


def spot_factor(mats, m, dist, flen=None):
    """Radiance's focal-distance rule: solid angle computed from d + flen instead of d.

    flen : the focal distance in world units (an instanced copy's); default the material's."""
    if not SPOT_FOCAL or mats.kind[m] != kinds.SPOT:
        return 1.0
    f = mats.spot_flen[m] if flen is None else flen
    return (dist / (dist + f)) ** 2
