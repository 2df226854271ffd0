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

from daylum.core import rows
from daylum.core.sampling import dot, frame, pick_rescaled, uniform_cone
from daylum.geometry.triangles import TriangleSet
from daylum.lights.quadric import Bubble, ConeFamily
from daylum.lights.spherical import sample_triangle, solid_angle
from daylum.materials import kinds
from daylum.materials.resolve import chain_colour

SAMPLEABLE = ("polygon", "mesh", "sphere", "bubble", "ring", "cone", "cup", "cylinder", "tube")
#: the cone family and its front side (+1 outward, -1 inward)
CONE_SIGN = {"cone": 1.0, "cylinder": 1.0, "cup": -1.0, "tube": -1.0}
#: polygons seen under more than this solid angle (sr) are sampled by solid angle
SOLID_MIN = 0.05
#: polygons with more triangles than this are always area sampled
SOLID_MAX_TRIS = 16


class LocalSource:
    """One emitting surface prepared for sampling.

    surf : geometry surface index; mat : material id; kind : primitive type; area : m^2;
    aim (3,) unit spotlight axis, flen its focal distance, maxrad the glow radius (world).
    """

    def __init__(self, gs, mat: int, mats=None):
        self.surf = gs.index
        self.mat = mat
        self.kind = gs.kind
        shape = gs.shape if hasattr(gs, "shape") else gs.local
        self.shape = shape
        self.area = float(shape.area)
        self._world_params(gs, mats)
        self.quad = None
        self._tset = None
        self.curved = False
        if self.kind in ("polygon", "mesh"):
            self.tris = np.asarray(shape.triangles, float)
            a = np.asarray(shape.tri_areas, float)
            self.cdf = np.cumsum(a) / a.sum()
            self.tri_n = np.asarray(shape.tri_normals, float)
            # a mesh that is not flat may hide parts of itself (one surface for shadow rays)
            self.curved = self.kind == "mesh" and float(np.ptp(self.tri_n, axis=0).max()) > 1e-9
        elif self.kind in CONE_SIGN:

            self.quad = ConeFamily(shape.p0, shape.p1, shape.r0, shape.r1, CONE_SIGN[self.kind],
                                   self.area)
        elif self.kind == "bubble":

            spot = mats is not None and mats.kind[mat] == kinds.SPOT
            self.quad = Bubble(shape.centre, shape.radius, -self.aim if spot else None,
                               float(mats.spot_cos[mat]) if spot else -1.0)
        elif self.kind == "sphere":
            self.c = np.asarray(shape.centre, float)
            self.r = float(shape.radius)
        elif self.kind == "ring":
            self.c = np.asarray(shape.centre, float)
            self.n = np.asarray(shape.normal, float)
            self.r0, self.r1 = float(shape.r0), float(shape.r1)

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

    # ------------------------------------------------------------------------------------
    def sample(self, x: np.ndarray, u1, u2, u3):
        """Sample the source from points x (n, 3).

        Returns wi (n, 3) unit direction x -> y, dist (n,), pdf (n,) per steradian (0 where
        the sample is useless), y (n, 3), ny (n, 3) outward/front normal at y.
        """
        n = len(x)
        if self.quad is not None:
            return self.quad.sample(x, u1, u2)
        if self.kind == "sphere":
            return self._sample_sphere(x, u1, u2)
        if self.curved:
            wi, d, pdf, y, ny = self._sample_area(x, u1, u2, u3)
            return wi, d, np.where(self._hidden(x, wi, d, y), 0.0, pdf), y, ny
        if self.kind in ("polygon", "mesh"):
            om = self._omegas(x)
            if om is not None:
                tot = om.sum(axis=1)
                use = tot > SOLID_MIN
                if np.all(use):
                    return self._sample_solid(x, om, tot, u1, u2, u3)
                if np.any(use):
                    out = [np.empty((n, 3)), np.empty(n), np.empty(n), np.empty((n, 3)),
                           np.empty((n, 3))]
                    a = self._sample_solid(x[use], om[use], tot[use], u1[use], u2[use],
                                           u3[use])
                    b = self._sample_area(x[~use], u1[~use], u2[~use], u3[~use])
                    for o, va, vb in zip(out, a, b):
                        o[use] = va
                        o[~use] = vb
                    return tuple(out)
            return self._sample_area(x, u1, u2, u3)
        return self._sample_area(x, u1, u2, u3)

    def _omegas(self, x):
        """Solid angles (n, m) of the front-facing triangles seen from x, or None."""
        if len(self.tris) > SOLID_MAX_TRIS:
            return None

        om = np.zeros((len(x), len(self.tris)))
        # only points that may see the polygon under more than SOLID_MIN get the exact value
        cen = self.tris.mean(axis=(0, 1))
        dx = x - cen
        d2 = dx[:, 0] ** 2 + dx[:, 1] ** 2 + dx[:, 2] ** 2  # (.. ** 2).sum(axis=1), its bits
        near = np.flatnonzero(self.area / np.maximum(d2, 1e-300) > 0.5 * SOLID_MIN)
        if len(near) == 0:
            return om
        xn = x[near]
        for k, tri in enumerate(self.tris):
            facing = (xn - tri[0]) @ self.tri_n[k] > 0
            om[near, k] = np.where(facing, solid_angle(xn, tri), 0.0)
        return om

    def _sample_solid(self, x, om, tot, u1, u2, u3):

        n = len(x)
        # u1 picks the triangle and is rescaled within its share (keeps (u1, u2) well spread)
        k, u1 = pick_rescaled(np.cumsum(om, axis=1) / tot[:, None], u1)
        wi = np.empty((n, 3))
        for j in np.unique(k):
            sel = k == j
            wi[sel] = sample_triangle(x[sel], self.tris[j], u1[sel], u2[sel])
        ny = self.tri_n[k]
        num = dot(self.tris[k, 0] - x, ny)
        den = dot(wi, ny)
        d = np.where(np.abs(den) > 1e-12, num / np.where(den != 0, den, 1.0), 0.0)
        d = np.maximum(d, 0.0)
        y = x + d[:, None] * wi
        pdf = np.where(d > 0, 1.0 / tot, 0.0)
        return wi, d, pdf, y, ny

    def _sample_area(self, x, u1, u2, u3):
        n = len(x)
        if self.kind in ("polygon", "mesh"):
            k = np.minimum(np.searchsorted(self.cdf, u1, side="right"), len(self.cdf) - 1)
            lo = np.where(k > 0, self.cdf[np.maximum(k - 1, 0)], 0.0)
            u1 = np.clip((u1 - lo) / np.maximum(self.cdf[k] - lo, 1e-300), 0.0, 1.0 - 1e-12)
            t = self.tris[k]
            su = np.sqrt(u1)
            b0 = 1 - su
            b1 = u2 * su
            y = b0[:, None] * t[:, 0] + b1[:, None] * t[:, 1] + (1 - b0 - b1)[:, None] * t[:, 2]
            ny = self.tri_n[k]
        elif self.kind == "ring":
            r = np.sqrt(self.r0**2 + u1 * (self.r1**2 - self.r0**2))
            phi = 2 * np.pi * u2

            nn = np.broadcast_to(self.n, (n, 3))
            ta, sa = frame(np.ascontiguousarray(nn))
            y = self.c + (r * np.cos(phi))[:, None] * ta + (r * np.sin(phi))[:, None] * sa
            ny = nn
        else:  # pragma: no cover - filtered by SAMPLEABLE
            raise ValueError(self.kind)
        v = y - x
        d = rows.norm(v)
        wi = v / np.maximum(d, 1e-300)[:, None]
        cosl = np.abs(dot(wi, ny))
        with np.errstate(divide="ignore", invalid="ignore"):
            pdf = np.where(cosl > 1e-9, d * d / (self.area * cosl), 0.0)
        return wi, d, pdf, y, ny

    def _hidden(self, x, wi, d, y) -> np.ndarray:
        """True (n,) where another part of this (curved) mesh lies between x and y."""
        if self._tset is None:

            self._tset = TriangleSet(self.tris, np.zeros(len(self.tris), np.int32),
                                     normals=self.tri_n)
        tmax = d * (1 - 1e-6) - 4 * self._tset.eps_at(y)
        return self._tset.occluded(x, wi, np.zeros(len(x)), np.maximum(tmax, 0.0))

    def _sample_sphere(self, x, u1, u2):
        v = self.c - x
        dc = np.linalg.norm(v, axis=1)
        axis = v / np.maximum(dc, 1e-300)[:, None]
        outside = dc > self.r * (1 + 1e-9)
        sin2 = np.where(outside, (self.r / np.maximum(dc, 1e-300)) ** 2, 0.0)
        cosmax = np.sqrt(np.maximum(0.0, 1 - sin2))
        wi = uniform_cone(axis, cosmax, u1, u2)
        # nearest intersection with the sphere
        b = dot(wi, v)
        disc = b * b - (dc * dc - self.r * self.r)
        t = b - np.sqrt(np.maximum(disc, 0.0))
        y = x + t[:, None] * wi
        ny = (y - self.c) / self.r
        omega = 2 * np.pi * (1 - cosmax)
        pdf = np.where(outside & (omega > 0), 1.0 / np.maximum(omega, 1e-300), 0.0)
        return wi, t, pdf, y, ny

    def pdf(self, x: np.ndarray, wi: np.ndarray, dist: np.ndarray, ny: np.ndarray) -> np.ndarray:
        """Solid-angle pdf (n,) of sampling the point at distance dist along wi from x."""
        if self.quad is not None:
            return self.quad.pdf(x, wi, dist, ny)
        if self.kind == "sphere":
            dc = np.linalg.norm(self.c - x, axis=1)
            sin2 = np.clip((self.r / np.maximum(dc, 1e-300)) ** 2, 0, 1)
            omega = 2 * np.pi * (1 - np.sqrt(1 - sin2))
            return np.where(dc > self.r, 1.0 / np.maximum(omega, 1e-300), 0.0)
        cosl = np.abs(dot(wi, ny))
        if self.kind in ("polygon", "mesh") and not self.curved:
            om = self._omegas(x)
            if om is not None:
                tot = om.sum(axis=1)
                with np.errstate(divide="ignore", invalid="ignore"):
                    area_pdf = np.where(cosl > 1e-9, dist * dist / (self.area * cosl), 0.0)
                return np.where(tot > SOLID_MIN, 1.0 / np.maximum(tot, 1e-300), area_pdf)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(cosl > 1e-9, dist * dist / (self.area * cosl), 0.0)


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
    # the axis and radius of this source in world coordinates (an instanced copy's own)
    if k == kinds.SPOT:
        ok = ok & (-(wi @ src.aim) >= mats.spot_cos[m])
    if k == kinds.GLOW:
        ok = ok & (dist <= src.maxrad)
    return np.where(ok[:, None], Le, 0.0)


def spot_factor(mats, m, dist, flen=None):
    """Radiance's focal-distance rule: solid angle computed from d + flen instead of d.

    flen : the focal distance in world units (an instanced copy's); default the material's."""
    if not SPOT_FOCAL or mats.kind[m] != kinds.SPOT:
        return 1.0
    f = mats.spot_flen[m] if flen is None else flen
    return (dist / (dist + f)) ** 2
