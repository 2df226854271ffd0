"""Polygon triangulation: ear clipping in the polygon's plane, seams (holes) included.

Radiance polygons may be concave and may have holes cut by a seam: the outline goes to the hole
along an edge, around the hole the other way, and back along the same edge. The vertex list is
then weakly simple (coincident vertices and edges); ear clipping handles it when points that
coincide with an ear's corners are not counted as lying inside that ear.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from daylum.geometry.earclip import LINKED, ear_clip, ear_clip_linked


@dataclass(frozen=True)
class PolygonTriangles:
    """Triangulation of one polygon.

    triangles : (m, 3, 3) float64 vertices, counter-clockwise around ``normal``.
    normal : (3,) unit Newell normal (right-hand rule over the vertex order).
    area : polygon area (length of the Newell area vector).
    note : why the polygon was dropped or what is odd about it ("" when nothing).

    A polygon whose vertices are off its mean plane by more than 1e-6 of its size is flattened
    onto that plane (Newell normal through the vertex centroid), as Radiance intersects it.
    """

    triangles: np.ndarray
    normal: np.ndarray
    area: float
    note: str = ""


def newell_area_vector(v: np.ndarray) -> np.ndarray:
    """Area vector of a closed polygon (n, 3): its length is the area, direction the normal."""
    w = v - v.mean(axis=0)
    return 0.5 * np.cross(w, np.roll(w, -1, axis=0)).sum(axis=0)


def plane_basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors u, w with u x w = n (n unit)."""
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(n, a)
    u /= np.linalg.norm(u)
    return u, np.cross(n, u)


def triangulate_polygon(vertices: np.ndarray) -> PolygonTriangles:
    """Triangulate a polygon given as (n, 3) float64 vertices in Radiance order."""
    v = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    empty = np.zeros((0, 3, 3))
    if len(v) < 3:
        return PolygonTriangles(empty, np.zeros(3), 0.0, f"fewer than 3 vertices ({len(v)})")
    size = float(np.max(v.max(axis=0) - v.min(axis=0)))
    av = newell_area_vector(v)
    area = float(np.linalg.norm(av))
    if not np.isfinite(area) or size == 0.0 or area <= 1e-12 * size * size:
        return PolygonTriangles(empty, np.zeros(3), 0.0, "degenerate polygon (zero area)")
    n = av / area
    note = ""
    off = (v - v.mean(axis=0)) @ n
    dev = float(np.max(np.abs(off)))
    if dev > 1e-3 * size:
        note = f"non-planar polygon (vertices up to {dev:.3g} from the mean plane)"
    if dev > 1e-6 * size:
        # as Radiance does, a non-planar polygon is taken in its mean (Newell) plane
        v = v - off[:, None] * n
    if len(v) == 3:
        return PolygonTriangles(v[None].copy(), n, area, note)
    v = _snap(v, SNAP * size)
    u, w = plane_basis(n)
    c = v.mean(axis=0)
    p2 = np.stack([(v - c) @ u, (v - c) @ w], axis=1)
    idx, stuck = (ear_clip if len(p2) <= LINKED else ear_clip_linked)(p2, size)
    if stuck and not note:
        note = "self-intersecting polygon (triangulated as well as possible)"
    tris = v[np.asarray(idx, dtype=np.int64).reshape(-1, 3)] if idx else empty
    return PolygonTriangles(tris, n, area, note)


#: vertices closer than this fraction of the polygon's size are one vertex (seams written with
#: slightly different numbers for the same point become exact)
SNAP = 1e-6


def _snap(v: np.ndarray, tol: float) -> np.ndarray:
    """Vertices (n, 3) with each one replaced by the first vertex within tol of it."""
    n = len(v)
    if n > 1024:  # the same rule through a k-d tree: memory and time near linear
        # deferred: scipy.spatial takes longer to import than most scenes take to build, and
        # only polygons of over 1024 vertices need it
        from scipy.spatial import cKDTree

        pairs = cKDTree(v).query_pairs(tol, p=np.inf, output_type="ndarray")
        if not len(pairs):
            return v
        first = np.arange(n)
        np.minimum.at(first, pairs[:, 1], pairs[:, 0])
        return v[first]
    d = np.max(np.abs(v[:, None, :] - v[None, :, :]), axis=2) <= tol
    first = np.argmax(d, axis=1)  # index of the first vertex within tol (itself at worst)
    if np.all(first == np.arange(n)):
        return v
    return v[first]


def convex_fan(v: np.ndarray):
    """Vectorised test of k polygons of c vertices each, v (k, c, 3), for a plain fan.

    Returns ok (k,) (planar, convex, not degenerate), unit normals (k, 3), areas (k,), and the
    fan's corner indices (c - 2, 3) that triangulate every ``ok`` polygon.
    """
    count = v.shape[1]
    w = v - v.mean(axis=1, keepdims=True)
    av = 0.5 * np.cross(w, np.roll(w, -1, axis=1)).sum(axis=1)
    area = np.linalg.norm(av, axis=1)
    size = np.max(v.max(axis=1) - v.min(axis=1), axis=1)
    ok = np.isfinite(area) & (area > 1e-9 * size * size)
    n = np.where(ok[:, None], av / np.where(ok, area, 1.0)[:, None], 0.0)
    if count > 3:
        dev = np.max(np.abs(np.einsum("knj,kj->kn", w, n)), axis=1)
        ok &= dev <= 1e-6 * size
        # convex when every corner turns the same way as the normal by a clear margin
        e_in = w - np.roll(w, 1, axis=1)
        e_out = np.roll(w, -1, axis=1) - w
        turn = np.einsum("knj,kj->kn", np.cross(e_in, e_out), n)
        ok &= np.all(turn > 1e-9 * size[:, None] ** 2, axis=1)
    fan = np.stack([np.zeros(count - 2, int), np.arange(1, count - 1), np.arange(2, count)], 1)
    return ok, n, area, fan


@dataclass(frozen=True)
class TriangulatedBatch:
    """Triangles of many polygons, grouped by polygon.

    triangles : (T, 3, 3) float64, the triangles of polygon k at ``start[k]:start[k+1]``.
    start : (k + 1,) int64 offsets; normal : (k, 3) unit Newell normals; area : (k,) areas.
    notes : list of (polygon number, note) for dropped or odd polygons.
    """

    triangles: np.ndarray
    start: np.ndarray
    normal: np.ndarray
    area: np.ndarray
    notes: list


def triangulate_batch(polys: list[np.ndarray]) -> TriangulatedBatch:
    """Triangulate many polygons into one array; convex ones are fanned without a loop.

    polys : list of (n_i, 3) float64 vertex arrays.
    """
    k = len(polys)
    normal = np.zeros((k, 3))
    area = np.zeros(k)
    notes: list = []
    parts: list[np.ndarray] = []  # triangle blocks
    owners: list[np.ndarray] = []  # polygon number of each triangle in the block
    counts = np.fromiter((len(v) for v in polys), dtype=np.int64, count=k)
    for count in np.unique(counts):
        members = np.flatnonzero(counts == count)
        if count < 3:
            for i in members:
                notes.append((int(i), f"fewer than 3 vertices ({count})"))
            continue
        v = np.stack([polys[i] for i in members])  # (m, count, 3)
        ok, n, a, fan = convex_fan(v)
        good = members[ok]
        normal[good], area[good] = n[ok], a[ok]
        parts.append(v[ok][:, fan].reshape(-1, 3, 3))
        owners.append(np.repeat(good, count - 2))
        for i in members[~ok]:
            res = triangulate_polygon(polys[i])
            if res.note:
                notes.append((int(i), res.note))
            if len(res.triangles):
                normal[i], area[i] = res.normal, res.area
                parts.append(res.triangles)
                owners.append(np.full(len(res.triangles), i))
    if not parts:
        return TriangulatedBatch(
            np.zeros((0, 3, 3)), np.zeros(k + 1, np.int64), normal, area, notes
        )
    tris = np.concatenate(parts)
    owner = np.concatenate(owners)
    order = np.argsort(owner, kind="stable")
    start = np.searchsorted(owner[order], np.arange(k + 1))
    return TriangulatedBatch(tris[order], start, normal, area, sorted(notes))
