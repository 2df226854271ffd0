"""All triangles of one frame in one Embree scene (float32), hits refined in float64.

Embree works in float32, so the triangles are shifted to their bounding-box centre and scaled
to about [-1, 1] before the cast; ray origins go through the same map in float64 first. Every
hit is then re-intersected in float64 with the plane of the triangle Embree returned, so the
distance and point carry float64 precision whatever the coordinates. A hit that the float64
answer puts behind the ray's start (a float32 self-hit) is skipped by casting the lane again
from just beyond it.
"""

from __future__ import annotations

import numpy as np

from daylum.core import rows

#: float32 unit roundoff
U32 = 2.0**-24
#: offsets are this many float32 ulps of the local coordinates (Embree's error is a few ulps)
K32 = 256.0
#: smallest local magnitude used for the offset scale (points near the centre)
FLOOR = 2.0**-8


class TriangleSet:
    """Embree triangle scene with float64 planes for refinement.

    tris : (m, 3, 3) float64 vertices (frame coordinates); surf : (m,) int32 surface index;
    uv : (m, 3, 2) float64 texture coordinates or None; normals : (m, 3) unit normals if already
    computed; vertex_normals : (m, 3, 3) unit shading normals at the corners or None. Keeps
    vertex 0 and the unit normal of each triangle in float64 (the full vertices only when
    there are texture coordinates or vertex normals).
    """

    def __init__(
        self,
        tris: np.ndarray,
        surf: np.ndarray,
        uv: np.ndarray | None = None,
        normals: np.ndarray | None = None,
        vertex_normals: np.ndarray | None = None,
    ):
        # deferred: embreex (native Embree) loads only when a scene has triangles
        from embreex import mesh_construction, rtcore_scene

        tris = np.asarray(tris, dtype=np.float64)
        self.count = len(tris)
        self.surf = np.asarray(surf, dtype=np.int32)
        self.uv = uv
        self.vn = vertex_normals
        # the full float64 triangles are kept only where barycentric weights are needed
        self.tris = tris if (uv is not None or vertex_normals is not None) else None
        flat = tris.reshape(-1, 3)
        self.lo, self.hi = flat.min(axis=0), flat.max(axis=0)
        self.centre = 0.5 * (self.lo + self.hi)
        self.scale = max(float(np.max(self.hi - self.lo)) * 0.5, 1e-300)
        if normals is None:
            cr = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
            ln = np.linalg.norm(cr, axis=1)
            normals = cr / np.where(ln > 0, ln, 1.0)[:, None]
        self.normals = normals
        # float64 vertex 0 relative to the centre: the plane used by the refinement
        self.v0c = tris[:, 0] - self.centre
        local = ((tris - self.centre) / self.scale).astype(np.float32)
        self._scene = rtcore_scene.EmbreeScene(robust=True)
        self._mesh = mesh_construction.TriangleMesh(self._scene, local)

    # -- frame helpers -------------------------------------------------------------------
    def eps_at(self, p: np.ndarray) -> np.ndarray:
        """Offset length (n,) for points p (n, 3): K32 float32 ulps of the local coordinate."""
        q = rows.max3(np.abs(p - self.centre)) / self.scale
        return K32 * U32 * self.scale * np.maximum(q, FLOOR)

    def _run(self, org, dirs, t0, t1, occlusion=False):
        """Cast rays org + t dirs for t in (t0, t1) (world) into Embree.

        Returns prim (n,) int64 (-1: none) and, unless ``occlusion``, the float32 distance of
        the hit in world units (n,). Each ray is first clipped to the frame's bounding box, so
        float32 sees origins near the geometry even for rays coming from far away.
        """
        n = len(org)
        prim = np.full(n, -1, dtype=np.int64)
        tw = np.full(n, np.inf)
        pad = 4 * K32 * U32 * self.scale
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            inv = 1.0 / np.where(dirs == 0.0, 1e-300, dirs)
            ta = (self.lo - pad - org) * inv
            tb = (self.hi + pad - org) * inv
        a = np.maximum(t0, rows.max3(np.minimum(ta, tb)) - pad)
        b = np.minimum(t1, rows.min3(np.maximum(ta, tb)) + pad)
        lanes = np.flatnonzero(a < b)
        if len(lanes) == 0:
            return prim, tw
        if len(lanes) == n:  # every ray meets the box (rays from inside a room): no gathers
            lanes = slice(None)
            o, d = org, dirs
        else:
            a, b = a[lanes], b[lanes]
            o, d = org[lanes], dirs[lanes]
        start = (o - self.centre + d * a[:, None]) / self.scale
        span = (b - a) / self.scale
        span = np.where(np.isfinite(span), np.minimum(span, 1e30), 1e30).astype(np.float32)
        o32 = np.ascontiguousarray(start, dtype=np.float32)
        d32 = np.ascontiguousarray(d, dtype=np.float32)
        if occlusion:
            prim[lanes] = self._scene.run(o32, d32, dists=span, query="OCCLUDED")
            return prim, tw
        res = self._scene.run(o32, d32, dists=span, output=1)
        prim[lanes] = res["primID"]
        tw[lanes] = a + res["tfar"].astype(np.float64) * self.scale
        return prim, tw

    # -- queries -------------------------------------------------------------------------
    def nearest(self, org, dirs, tmin, tmax):
        """Nearest triangle hit with tmin < t < tmax (float64 t): (t (n,), tri (n,) int64).

        Misses have t = inf and tri = -1.
        """
        n = len(org)
        t = np.full(n, np.inf)
        tri = np.full(n, -1, dtype=np.int64)
        lanes = np.arange(n)
        t0 = tmin.copy()
        oc = org - self.centre
        for _round in range(4):
            if len(lanes) == 0:
                break
            if _round == 0:  # every lane: the arrays themselves
                prim, t_emb = self._run(org, dirs, t0, tmax)
            else:
                prim, t_emb = self._run(org[lanes], dirs[lanes], t0[lanes], tmax[lanes])
            got = prim >= 0
            if not np.any(got):
                break
            lanes, prim, t_emb = lanes[got], prim[got], t_emb[got]
            nrm = self.normals[prim]
            dn = np.einsum("ij,ij->i", dirs[lanes], nrm)
            num = np.einsum("ij,ij->i", self.v0c[prim] - oc[lanes], nrm)
            grazing = np.abs(dn) < 1e-12
            t_ref = np.where(grazing, t_emb, num / np.where(grazing, 1.0, dn))
            good = (t_ref > tmin[lanes]) & (t_ref < tmax[lanes])
            t[lanes[good]] = t_ref[good]
            tri[lanes[good]] = prim[good]
            # float32 self-hits (behind the start in float64): cast again from just beyond
            redo = t_ref <= tmin[lanes]
            if not np.any(redo):
                break
            lanes = lanes[redo]
            p = org[lanes] + dirs[lanes] * t_emb[redo][:, None]
            t0[lanes] = np.maximum(t_emb[redo], tmin[lanes]) + self.eps_at(p)
        return t, tri

    def occluded(self, org, dirs, tmin, tmax):
        """True (n,) where some triangle lies between tmin and tmax."""
        prim, _ = self._run(org, dirs, tmin, tmax, occlusion=True)
        return prim >= 0

    def details(self, org, dirs, t, tri):
        """Hit point P, front normal N, uv and shading normal Ns for hits (tri >= 0)."""
        P = org + dirs * t[:, None]
        N = self.normals[tri]
        uv = np.zeros((len(tri), 2))
        Ns = N
        if self.tris is not None:
            b = barycentric(P, self.tris[tri])
            if self.uv is not None:
                uv = np.einsum("ij,ijk->ik", b, self.uv[tri])
            if self.vn is not None:
                Ns = np.einsum("ij,ijk->ik", b, self.vn[tri])
                Ns /= np.maximum(rows.norm(Ns), 1e-300)[:, None]
        return P, N, uv, Ns


def barycentric(P: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Barycentric weights (n, 3) of points P (n, 3) in triangles tri (n, 3, 3)."""
    v0 = tri[:, 1] - tri[:, 0]
    v1 = tri[:, 2] - tri[:, 0]
    v2 = P - tri[:, 0]
    d00 = np.einsum("ij,ij->i", v0, v0)
    d01 = np.einsum("ij,ij->i", v0, v1)
    d11 = np.einsum("ij,ij->i", v1, v1)
    d20 = np.einsum("ij,ij->i", v2, v0)
    d21 = np.einsum("ij,ij->i", v2, v1)
    den = d00 * d11 - d01 * d01
    den = np.where(den != 0, den, 1.0)
    b1 = (d11 * d20 - d01 * d21) / den
    b2 = (d00 * d21 - d01 * d20) / den
    return np.stack([1.0 - b1 - b2, b1, b2], axis=1)
