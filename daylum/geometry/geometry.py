"""The built Geometry: nearest-hit and occlusion queries over triangles, quadrics, instances."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from daylum.core import rows
from daylum.geometry.broad import BoxSet, nearest_per_lane
from daylum.geometry.hits import Hits, offset_origins

#: float64 offsets are this many ulps-of-1 times the point's magnitude (2^-40 ~ 9e-13)
REL64 = 2.0**-40


@dataclass(frozen=True, eq=False)
class InstanceGroup:
    """Every placement of one shared sub-geometry (world = matrix @ local).

    matrix, inverse : (m, 4, 4); offset : (m,) position of each placement's first surface in
    the parent's surfaces; lo, hi : (m, 3) world bounding boxes.
    """

    geom: Geometry
    matrix: np.ndarray
    inverse: np.ndarray
    offset: np.ndarray
    lo: np.ndarray
    hi: np.ndarray


class Geometry:
    """Everything a ray can hit, built once from a Scene (see ``daylum.geometry.build``).

    surfaces : tuple of GeomSurface, indexed by ``Hits.surf``.
    bounds : (lo (3,), hi (3,)) float64 world bounding box.
    warnings : tuple of SceneError notes (dropped degenerate polygons, non-planar ones, ...).
    """

    def __init__(self, surfaces, triangles, quadrics, groups, warnings):
        self.surfaces = tuple(surfaces)
        self.warnings = tuple(warnings)
        self._tris = triangles  # TriangleSet or None
        self._tables = tuple(quadrics)  # SphereTable / ConeTable / RingTable
        self._groups = tuple(groups)
        # one broad phase over every quadric and every placed instance
        los, his, owner, local = [], [], [], []
        for k, part in enumerate(list(self._tables) + list(self._groups)):
            lo, hi = part.bounds() if k < len(self._tables) else (part.lo, part.hi)
            los.append(lo)
            his.append(hi)
            owner.append(np.full(len(lo), k))
            local.append(np.arange(len(lo)))
        self._broad = None
        if los:
            self._broad = BoxSet(np.concatenate(los), np.concatenate(his))
            self._owner = np.concatenate(owner)
            self._local = np.concatenate(local)
        if self._tris is not None:
            los.append(self._tris.lo[None])
            his.append(self._tris.hi[None])
        if los:
            self.bounds = (np.concatenate(los).min(axis=0), np.concatenate(his).max(axis=0))
            self._extent = float(np.max(self.bounds[1] - self.bounds[0]))
        else:
            self.bounds = (np.zeros(3), np.zeros(3))
            self._extent = 1.0

    def __repr__(self) -> str:
        kinds: dict[str, int] = {}
        for s in self.surfaces:
            kinds[s.kind] = kinds.get(s.kind, 0) + 1
        return f"Geometry({', '.join(f'{v} {k}' for k, v in sorted(kinds.items()))})"

    def eps_at(self, P: np.ndarray) -> np.ndarray:
        """Offset length (n,) at points P (n, 3): float64 roundoff, and Embree's if triangles."""
        P = np.asarray(P, dtype=np.float64).reshape(-1, 3)
        e = REL64 * np.maximum(rows.max3(np.abs(P)), self._extent)
        if self._tris is not None:
            e = np.maximum(e, self._tris.eps_at(P))
        return e

    offset_origins = staticmethod(offset_origins)

    # ----------------------------------------------------------------------------------
    def intersect(self, org, dirs, tmin=None, tmax=None) -> Hits:
        """Nearest hits of rays org + t dirs with tmin < t < tmax.

        org, dirs : (n, 3) float64, dirs unit; tmin, tmax : scalar or (n,) (default 0, inf).
        """
        org, dirs, tmin, tmax = _rays(org, dirs, tmin, tmax)
        if self._broad is None and self._tris is not None:
            return self._intersect_triangles(org, dirs, tmin, tmax)
        n = len(org)
        best = tmax.copy()
        who = np.full(n, -1, dtype=np.int64)  # -2 triangles, table number, -3 instance
        idx = np.full(n, -1, dtype=np.int64)
        out = Hits.empty(n)
        if self._tris is not None:
            t, j = self._tris.nearest(org, dirs, tmin, best)
            got = j >= 0
            best[got], who[got], idx[got] = t[got], -2, j[got]
        if self._broad is not None and n:
            lanes, box = self._broad.pairs(org, dirs, tmin, tmax, best)
            owner, local = self._owner[box], self._local[box]
            for k, table in enumerate(self._tables):
                sel = owner == k
                if not np.any(sel):
                    continue
                ln, j = lanes[sel], local[sel]
                t = table.hit_pairs(org[ln], dirs[ln], j, tmin[ln], best[ln])
                win, pick = nearest_per_lane(ln, t)
                best[win], who[win], idx[win] = t[pick], k, j[pick]
            for g, group in enumerate(self._groups):
                sel = owner == len(self._tables) + g
                if np.any(sel):
                    self._intersect_group(group, org, dirs, tmin, best, who, out, lanes[sel],
                                          local[sel])  # fmt: skip
        for k, comp in [(-2, self._tris)] + list(enumerate(self._tables)):
            ln = np.flatnonzero(who == k)
            if len(ln) == 0:
                continue
            j = idx[ln]
            P, N, uv, Ns = comp.details(org[ln], dirs[ln], best[ln], j)
            out.P[ln], out.N[ln], out.uv[ln], out.surf[ln] = P, N, uv, comp.surf[j]
            out.Ns[ln] = Ns
        hit = who != -1
        out.hit[:] = hit
        out.t[hit] = best[hit]
        if np.any(hit):
            out.eps[hit] = np.maximum(out.eps[hit], self.eps_at(out.P[hit]))
        return out

    def _intersect_triangles(self, org, dirs, tmin, tmax) -> Hits:
        """intersect() when there are triangles only: the same hits without the bookkeeping
        of which part of the geometry won each lane."""
        out = Hits.empty(len(org))
        t, j = self._tris.nearest(org, dirs, tmin, tmax)
        ln = np.flatnonzero(j >= 0)
        if len(ln):
            jj = j[ln]
            tl = t[ln]
            P, N, uv, Ns = self._tris.details(org[ln], dirs[ln], tl, jj)
            out.P[ln], out.N[ln], out.uv[ln], out.surf[ln] = P, N, uv, self._tris.surf[jj]
            out.Ns[ln] = Ns
            out.hit[ln] = True
            out.t[ln] = tl
            out.eps[ln] = self.eps_at(P)
        return out

    def _intersect_group(self, group, org, dirs, tmin, best, who, out, ln, inst):
        o_l, d_l, f = _to_local(group.inverse[inst], org[ln], dirs[ln])
        sub = group.geom.intersect(o_l, d_l, tmin[ln] * f, best[ln] * f)
        tw = np.where(sub.hit, sub.t / f, np.inf)
        tw = np.where(tw < best[ln], tw, np.inf)
        win, pick = nearest_per_lane(ln, tw)
        if len(win) == 0:
            return
        M = group.matrix[inst[pick]]
        best[win], who[win] = tw[pick], -3
        out.P[win] = np.einsum("mij,mj->mi", M[:, :3, :3], sub.P[pick]) + M[:, :3, 3]
        N = np.einsum("mij,mj->mi", M[:, :3, :3], sub.N[pick])
        out.N[win] = N / rows.norm(N)[:, None]
        Ns = np.einsum("mij,mj->mi", M[:, :3, :3], sub.Ns[pick])
        out.Ns[win] = Ns / rows.norm(Ns)[:, None]
        out.uv[win] = sub.uv[pick]
        out.eps[win] = sub.eps[pick] / f[pick]
        out.surf[win] = sub.surf[pick] + group.offset[inst[pick]]

    def occluded(self, org, dirs, tmax=None, tmin=None) -> np.ndarray:
        """True (n,) where something lies between org (after tmin) and org + tmax dirs.

        The end point is excluded by its offset length, so a shadow ray may be cast with the
        exact distance to a point sampled on a light source. org, dirs : (n, 3) float64.
        """
        org, dirs, tmin, tmax = _rays(org, dirs, tmin, tmax)
        fin = np.isfinite(tmax)
        t1 = tmax.copy()
        if np.any(fin):
            t1[fin] -= self.eps_at(org[fin] + dirs[fin] * tmax[fin, None])
        return self._occluded(org, dirs, tmin, t1)

    def _occluded(self, org, dirs, tmin, tmax) -> np.ndarray:
        n = len(org)
        occ = np.zeros(n, dtype=bool)
        live = np.flatnonzero(tmax > tmin)
        if self._tris is not None and len(live):
            o = self._tris.occluded(org[live], dirs[live], tmin[live], tmax[live])
            occ[live[o]] = True
            live = live[~o]
        if self._broad is None or len(live) == 0:
            return occ
        o, d, t0, t1 = org[live], dirs[live], tmin[live], tmax[live]
        lanes, box = self._broad.pairs(o, d, t0, t1, t1)
        owner, local = self._owner[box], self._local[box]
        hit = np.zeros(len(live), dtype=bool)
        for k, table in enumerate(self._tables):
            sel = (owner == k) & ~hit[lanes]
            ln, j = lanes[sel], local[sel]
            t = table.hit_pairs(o[ln], d[ln], j, t0[ln], t1[ln])
            hit[ln[np.isfinite(t)]] = True
        for g, group in enumerate(self._groups):
            sel = (owner == len(self._tables) + g) & ~hit[lanes]
            if not np.any(sel):
                continue
            ln, inst = lanes[sel], local[sel]
            o_l, d_l, f = _to_local(group.inverse[inst], o[ln], d[ln])
            hit[ln[group.geom._occluded(o_l, d_l, t0[ln] * f, t1[ln] * f)]] = True
        occ[live[hit]] = True
        return occ


def _rays(org, dirs, tmin, tmax):
    org = np.ascontiguousarray(org, dtype=np.float64).reshape(-1, 3)
    dirs = np.ascontiguousarray(dirs, dtype=np.float64).reshape(-1, 3)
    n = len(org)
    if len(dirs) != n:
        dirs = np.ascontiguousarray(np.broadcast_to(dirs, (n, 3)))
    tmin = np.zeros(n) if tmin is None else np.broadcast_to(np.asarray(tmin, float), (n,)).copy()
    if tmax is None:
        tmax = np.full(n, np.inf)
    else:
        tmax = np.broadcast_to(np.asarray(tmax, float), (n,)).copy()
    return org, dirs, tmin, tmax


def _to_local(inverse, org, dirs):
    """Rays in instance frames (inverse (m, 4, 4) per ray): origins, unit dirs, local/world t."""
    lin = inverse[:, :3, :3]
    o = np.einsum("mij,mj->mi", lin, org) + inverse[:, :3, 3]
    d = np.einsum("mij,mj->mi", lin, dirs)
    f = rows.norm(d)
    return o, d / f[:, None], f
