"""How each shape of local light source is sampled: one class per shape, one table.

A shape sampler is made from the source's geometry (``make(kind, shape, source, mats)``) and
gives ``sample(x, u1, u2, u3) -> (wi, dist, pdf, y, ny)`` (for points x (n, 3): the unit
directions to a point y on the source, its distance, the solid-angle density, y and the
source's front normal there), ``pdf(x, wi, dist, ny)`` of the same, and what virtual sources
need: ``centre()`` (a point prisms aim at), ``flat_normal()`` (None unless flat) and
``hits(o, d)`` (rays meeting the source; True where the shape cannot tell). Adding a shape:
one class here (or in ``quadric``) and one line of ``SHAPES``.
"""

from __future__ import annotations

import numpy as np

from daylum.core import rows
from daylum.core.sampling import dot, frame, pick_rescaled, uniform_cone
from daylum.geometry.triangles import TriangleSet
from daylum.lights.quadric import Bubble, ConeFamily
from daylum.lights.spherical import sample_triangle, solid_angle
from daylum.materials import kinds

#: the cone family and its front side (+1 outward, -1 inward)
CONE_SIGN = {"cone": 1.0, "cylinder": 1.0, "cup": -1.0, "tube": -1.0}
#: polygons seen under more than this solid angle (sr) are sampled by solid angle
SOLID_MIN = 0.05
#: polygons with more triangles than this are always area sampled
SOLID_MAX_TRIS = 16


def _area_pdf(dist, cosl, area):
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(cosl > 1e-9, dist * dist / (area * cosl), 0.0)


def _towards(x, y, ny, area):
    """(wi, dist, area-sampling pdf) from points x to points y (front normals ny)."""
    v = y - x
    d = rows.norm(v)
    wi = v / np.maximum(d, 1e-300)[:, None]
    return wi, d, _area_pdf(d, np.abs(dot(wi, ny)), area)


class TriangleShape:
    """Polygons and meshes: by solid angle where a flat source is seen large (few triangles,
    more than SOLID_MIN sr), else by area; a curved mesh that may hide parts of itself gets
    its own shadow test."""

    def __init__(self, kind, shape, source, mats):
        self.area = float(shape.area)
        self.tris = np.asarray(shape.triangles, float)
        a = np.asarray(shape.tri_areas, float)
        self.cdf = np.cumsum(a) / a.sum()
        self.tri_n = np.asarray(shape.tri_normals, float)
        # a mesh that is not flat may hide parts of itself (one surface for shadow rays)
        self.curved = kind == "mesh" and float(np.ptp(self.tri_n, axis=0).max()) > 1e-9
        self._tset = None

    def sample(self, x, u1, u2, u3):
        n = len(x)
        if self.curved:
            wi, d, pdf, y, ny = self._sample_area(x, u1, u2)
            return wi, d, np.where(self._hidden(x, wi, d, y), 0.0, pdf), y, ny
        om = self._omegas(x)
        if om is None:
            return self._sample_area(x, u1, u2)
        tot = om.sum(axis=1)
        use = tot > SOLID_MIN
        if np.all(use):
            return self._sample_solid(x, om, tot, u1, u2)
        if not np.any(use):
            return self._sample_area(x, u1, u2)
        out = [np.empty((n, 3)), np.empty(n), np.empty(n), np.empty((n, 3)), np.empty((n, 3))]
        a = self._sample_solid(x[use], om[use], tot[use], u1[use], u2[use])
        b = self._sample_area(x[~use], u1[~use], u2[~use])
        for o, va, vb in zip(out, a, b):
            o[use] = va
            o[~use] = vb
        return tuple(out)

    def pdf(self, x, wi, dist, ny):
        cosl = np.abs(dot(wi, ny))
        if not self.curved:
            om = self._omegas(x)
            if om is not None:
                tot = om.sum(axis=1)
                return np.where(tot > SOLID_MIN, 1.0 / np.maximum(tot, 1e-300),
                                _area_pdf(dist, cosl, self.area))
        return _area_pdf(dist, cosl, self.area)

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

    def _sample_solid(self, x, om, tot, u1, u2):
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

    def _sample_area(self, x, u1, u2):
        k = np.minimum(np.searchsorted(self.cdf, u1, side="right"), len(self.cdf) - 1)
        lo = np.where(k > 0, self.cdf[np.maximum(k - 1, 0)], 0.0)
        u1 = np.clip((u1 - lo) / np.maximum(self.cdf[k] - lo, 1e-300), 0.0, 1.0 - 1e-12)
        t = self.tris[k]
        su = np.sqrt(u1)
        b0 = 1 - su
        b1 = u2 * su
        y = b0[:, None] * t[:, 0] + b1[:, None] * t[:, 1] + (1 - b0 - b1)[:, None] * t[:, 2]
        ny = self.tri_n[k]
        wi, d, pdf = _towards(x, y, ny, self.area)
        return wi, d, pdf, y, ny

    def _hidden(self, x, wi, d, y) -> np.ndarray:
        """True (n,) where another part of this (curved) mesh lies between x and y."""
        if self._tset is None:
            self._tset = TriangleSet(self.tris, np.zeros(len(self.tris), np.int32),
                                     normals=self.tri_n)
        tmax = d * (1 - 1e-6) - 4 * self._tset.eps_at(y)
        return self._tset.occluded(x, wi, np.zeros(len(x)), np.maximum(tmax, 0.0))

    def centre(self):
        tri = self.tris
        a = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
        c = tri.mean(axis=1)
        return (c * a[:, None]).sum(axis=0) / a.sum() if a.sum() > 0 else c.mean(axis=0)

    def flat_normal(self):
        return None if self.curved else np.asarray(self.tri_n[0], float)

    def hits(self, o, d):
        if len(self.tris) > 64:
            return np.ones(len(o), bool)
        return _hits_triangles(o, d, self.tris)


class SphereShape:
    """Spheres: directions uniform in the cone the sphere subtends (nothing from inside)."""

    def __init__(self, kind, shape, source, mats):
        self.c = np.asarray(shape.centre, float)
        self.r = float(shape.radius)

    def sample(self, x, u1, u2, u3):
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

    def pdf(self, x, wi, dist, ny):
        dc = np.linalg.norm(self.c - x, axis=1)
        sin2 = np.clip((self.r / np.maximum(dc, 1e-300)) ** 2, 0, 1)
        omega = 2 * np.pi * (1 - np.sqrt(1 - sin2))
        return np.where(dc > self.r, 1.0 / np.maximum(omega, 1e-300), 0.0)

    def centre(self):
        return self.c

    def flat_normal(self):
        return None

    def hits(self, o, d):
        oc = self.c - o
        along = np.einsum("ij,ij->i", oc, d)
        return (along > 0) & (np.einsum("ij,ij->i", oc, oc) - along ** 2 < self.r ** 2)


class RingShape:
    """Discs and annuli: by area."""

    def __init__(self, kind, shape, source, mats):
        self.area = float(shape.area)
        self.c = np.asarray(shape.centre, float)
        self.n = np.asarray(shape.normal, float)
        self.r0, self.r1 = float(shape.r0), float(shape.r1)

    def sample(self, x, u1, u2, u3):
        n = len(x)
        r = np.sqrt(self.r0**2 + u1 * (self.r1**2 - self.r0**2))
        phi = 2 * np.pi * u2
        nn = np.broadcast_to(self.n, (n, 3))
        ta, sa = frame(np.ascontiguousarray(nn))
        y = self.c + (r * np.cos(phi))[:, None] * ta + (r * np.sin(phi))[:, None] * sa
        wi, d, pdf = _towards(x, y, nn, self.area)
        return wi, d, pdf, y, nn

    def pdf(self, x, wi, dist, ny):
        return _area_pdf(dist, np.abs(dot(wi, ny)), self.area)

    def centre(self):
        return self.c

    def flat_normal(self):
        return self.n

    def hits(self, o, d):
        dn = d @ self.n
        t = ((self.c - o) @ self.n) / np.where(np.abs(dn) > 1e-300, dn, 1e-300)
        rr = np.linalg.norm(o + t[:, None] * d - self.c, axis=1)
        return (np.abs(dn) > 1e-300) & (t > 0) & (rr >= self.r0) & (rr <= self.r1)


class _Quadric:
    """Cones, cups, cylinders, tubes (``quadric.ConeFamily``) and bubbles (``quadric.Bubble``,
    a spotlight bubble only in its beam)."""

    def __init__(self, kind, shape, source, mats):
        if kind in CONE_SIGN:
            self.q = ConeFamily(shape.p0, shape.p1, shape.r0, shape.r1, CONE_SIGN[kind],
                                float(shape.area))
            self._centre = 0.5 * (np.asarray(shape.p0, float) + np.asarray(shape.p1, float))
        else:
            spot = mats is not None and mats.kind[source.mat] == kinds.SPOT
            self.q = Bubble(shape.centre, shape.radius, -source.aim if spot else None,
                            float(mats.spot_cos[source.mat]) if spot else -1.0)
            self._centre = np.asarray(shape.centre, float)

    def sample(self, x, u1, u2, u3):
        return self.q.sample(x, u1, u2)

    def pdf(self, x, wi, dist, ny):
        return self.q.pdf(x, wi, dist, ny)

    def centre(self):
        return self._centre

    def flat_normal(self):
        return None

    def hits(self, o, d):
        return np.ones(len(o), bool)


#: local light source shapes -> their samplers
SHAPES = {"polygon": TriangleShape, "mesh": TriangleShape, "sphere": SphereShape,
          "ring": RingShape, "bubble": _Quadric, "cone": _Quadric, "cup": _Quadric,
          "cylinder": _Quadric, "tube": _Quadric}


def _hits_triangles(o, d, tris):
    """(n,) bool: rays o, d (n, 3) meet any of the triangles tris (m, 3, 3) ahead."""
    e1 = tris[:, 1] - tris[:, 0]
    e2 = tris[:, 2] - tris[:, 0]
    pv = np.cross(d[:, None, :], e2[None])
    det = np.einsum("nmk,mk->nm", pv, e1)
    ok = np.abs(det) > 1e-300
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    tv = o[:, None, :] - tris[None, :, 0]
    u = np.einsum("nmk,nmk->nm", tv, pv) * inv
    qv = np.cross(tv, e1[None])
    v = np.einsum("nk,nmk->nm", d, qv) * inv
    t = np.einsum("nmk,mk->nm", qv, e2) * inv
    return np.any(ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0), axis=1)
