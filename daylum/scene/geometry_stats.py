"""Vectorized facts about surface arguments: polygon quality and bounding boxes.

Polygons are grouped by vertex count so that normals (Newell's method), areas and planarity
are computed with numpy over (k, n, 3) arrays.
"""

from __future__ import annotations

from collections import defaultdict
from itertools import chain

import numpy as np

from daylum.rad.primitive import Primitive


def polygon_groups(prims: list[Primitive]) -> dict[int, tuple[list[int], np.ndarray]]:
    """Group polygons by vertex count: n -> (indices into ``prims``, (k, n, 3) float64)."""
    lens = [len(p.rargs) for p in prims]
    if lens and lens.count(lens[0]) == len(lens):  # one vertex count (a mesh's triangles)
        n = lens[0] // 3
        flat = np.fromiter(chain.from_iterable(p.rargs for p in prims), dtype=np.float64,
                           count=len(prims) * lens[0])
        return {n: (list(range(len(prims))), flat.reshape(len(prims), lens[0])[:, :3 * n]
                    .reshape(len(prims), n, 3))}
    by_n: dict[int, list[int]] = defaultdict(list)
    for i, k in enumerate(lens):
        by_n[k // 3].append(i)
    out = {}
    for n, idx in by_n.items():
        flat = np.fromiter(chain.from_iterable(prims[i].rargs for i in idx),
                           dtype=np.float64, count=len(idx) * 3 * n)
        out[n] = (idx, flat.reshape(len(idx), n, 3))
    return out


def polygon_quality(v: np.ndarray, rel_tol: float = 1e-5, abs_tol: float = 1e-6):
    """Area, planarity deviation and size of polygons.

    v : (k, n, 3) float64 vertices. Returns area (k,), deviation (k,) (largest distance of a
    vertex from the plane through the centroid along the mean normal), size (k,) (bounding-box
    diagonal),
    nonplanar (k,) bool (deviation above max(abs_tol, rel_tol * size)).
    """
    # sum of the fan's cross products from vertex 0 = 2 * area * normal (concave too)
    d = v[:, 1:, :] - v[:, :1, :]
    a, b = d[:, :-1, :], d[:, 1:, :]
    nrm = np.empty((v.shape[0], 3))
    nrm[:, 0] = (a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]).sum(axis=1)
    nrm[:, 1] = (a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]).sum(axis=1)
    nrm[:, 2] = (a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]).sum(axis=1)
    twice = np.sqrt(np.einsum("kj,kj->k", nrm, nrm))
    area = 0.5 * twice
    hi, lo = v[:, 0].copy(), v[:, 0].copy()
    for c in range(1, v.shape[1]):  # numpy's max(axis=1) over a few vertices is 10x slower
        np.maximum(hi, v[:, c], out=hi)
        np.minimum(lo, v[:, c], out=lo)
    size = np.sqrt(((hi - lo) ** 2).sum(axis=1))
    flat = twice > 0
    unit = np.divide(nrm, twice[:, None], out=np.zeros_like(nrm), where=flat[:, None])
    off = np.einsum("kj,kj->k", v.mean(axis=1), unit)
    dev = np.abs(np.einsum("knj,kj->kn", v, unit) - off[:, None]).max(axis=1)
    dev[~flat] = 0.0
    nonplanar = dev > np.maximum(abs_tol, rel_tol * size)
    return area, dev, size, nonplanar


def _disc_extent(axis: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Half extents (m, 3) along x y z of discs of radius r (m,) with normals axis (m, 3)."""
    ln = np.linalg.norm(axis, axis=1, keepdims=True)
    a = np.divide(axis, ln, out=np.zeros_like(axis), where=ln > 0)
    return np.abs(r)[:, None] * np.sqrt(np.clip(1.0 - a * a, 0.0, 1.0))


def surface_bounds(prims: list[Primitive], groups=None) -> tuple[np.ndarray, np.ndarray] | None:
    """Axis-aligned bounds (lo (3,), hi (3,)) of finite surfaces, or None if there are none.

    Distant ``source`` surfaces and meshes (not read by this stage) are left out.
    """
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    polys = [p for p in prims if p.type == "polygon"]
    if groups is None and polys:
        groups = polygon_groups(polys)
    for _idx, v in (groups or {}).values():
        lo = np.minimum(lo, v.min(axis=(0, 1)))
        hi = np.maximum(hi, v.max(axis=(0, 1)))
    sph = [p.rargs for p in prims if p.type in ("sphere", "bubble")]
    if sph:
        a = np.asarray(sph, dtype=np.float64)
        r = np.abs(a[:, 3:4])
        lo = np.minimum(lo, (a[:, :3] - r).min(axis=0))
        hi = np.maximum(hi, (a[:, :3] + r).max(axis=0))
    cones = [p.rargs for p in prims if p.type in ("cone", "cup")]
    cyls = [p.rargs[:7] + (p.rargs[6],) for p in prims if p.type in ("cylinder", "tube")]
    if cones or cyls:
        a = np.asarray(cones + cyls, dtype=np.float64)
        axis = a[:, 3:6] - a[:, 0:3]
        for pt, r in ((a[:, 0:3], a[:, 6]), (a[:, 3:6], a[:, 7])):
            e = _disc_extent(axis, r)
            lo = np.minimum(lo, (pt - e).min(axis=0))
            hi = np.maximum(hi, (pt + e).max(axis=0))
    rings = [p.rargs for p in prims if p.type == "ring"]
    if rings:
        a = np.asarray(rings, dtype=np.float64)
        e = _disc_extent(a[:, 3:6], np.maximum(np.abs(a[:, 6]), np.abs(a[:, 7])))
        lo = np.minimum(lo, (a[:, :3] - e).min(axis=0))
        hi = np.maximum(hi, (a[:, :3] + e).max(axis=0))
    if not np.all(np.isfinite(lo)):
        return None
    return lo, hi


def transformed_bounds(lo: np.ndarray, hi: np.ndarray, transform) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of a box after a transform (its 8 corners transformed)."""
    corners = np.array([[(hi if (k >> a) & 1 else lo)[a] for a in range(3)] for k in range(8)])
    w = transform.apply_points(corners)
    return w.min(axis=0), w.max(axis=0)
