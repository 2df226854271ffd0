"""A triangle mesh of a scene for drawing (quadrics tessellated here only, never for tracing)."""

from __future__ import annotations

import numpy as np

from daylum.geometry.build import build
from daylum.geometry.surface import GeomSurface
from daylum.geometry.triangulate import plane_basis


def display_mesh(scene, *, segments: int = 32, geometry=None):
    """Vertices (m, 3) float64, faces (k, 3) int64, surface (k,) int64 for drawing a scene.

    ``surface`` indexes ``build(scene).surfaces`` (pass ``geometry`` to reuse a built one).
    Quadrics are cut into ``segments`` around their axis; triangles keep their front side
    counter-clockwise.
    """
    if geometry is None:
        geometry = build(scene)
    verts, faces, surf = [], [], []
    base = 0
    for gs in geometry.surfaces:
        tris = surface_triangles(gs, segments)
        if len(tris) == 0:
            continue
        verts.append(tris.reshape(-1, 3))
        faces.append(base + np.arange(3 * len(tris)).reshape(-1, 3))
        surf.append(np.full(len(tris), gs.index))
        base += 3 * len(tris)
    if not verts:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), np.zeros(0, dtype=np.int64)
    return np.concatenate(verts), np.concatenate(faces), np.concatenate(surf)


def surface_triangles(gs: GeomSurface, segments: int = 32) -> np.ndarray:
    """World-space triangles (m, 3, 3) approximating one surface (front side CCW)."""
    sh = gs.shape
    if sh.triangles is not None:
        return sh.triangles
    if sh.kind in ("sphere", "bubble"):
        tris = _sphere(sh.centre, sh.radius, segments)
    elif sh.kind in ("cone", "cup", "cylinder", "tube"):
        tris = _cone(sh.p0, sh.p1, sh.r0, sh.r1, segments)
    elif sh.kind == "ring":
        tris = _ring(sh.centre, sh.normal, sh.r0, sh.r1, segments)
    else:
        return np.zeros((0, 3, 3))
    if sh.kind in ("bubble", "cup", "tube"):
        tris = tris[:, ::-1]
    return tris


def _grid(rows: np.ndarray) -> np.ndarray:
    """Triangles (m, 3, 3) between consecutive rows (r, s, 3) of a closed-around surface."""
    a, b = rows[:-1], rows[1:]
    a1, b1 = np.roll(a, -1, axis=1), np.roll(b, -1, axis=1)
    t1 = np.stack([a, a1, b1], axis=2).reshape(-1, 3, 3)
    t2 = np.stack([a, b1, b], axis=2).reshape(-1, 3, 3)
    tris = np.concatenate([t1, t2])
    area = np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)
    return tris[area > 0]


def _sphere(c, r, seg):
    th = np.linspace(0.0, np.pi, seg // 2 + 1)[:, None]
    ph = np.linspace(0.0, 2 * np.pi, seg, endpoint=False)[None, :]
    # rows from the south pole up, around counter-clockwise: outward-facing triangles
    z = -np.cos(th) * np.ones_like(ph)
    x = np.sin(th) * np.cos(ph)
    y = np.sin(th) * np.sin(ph)
    return _grid(c + r * np.stack([x, y, z], axis=-1))


def _cone(p0, p1, r0, r1, seg):
    a = (p1 - p0) / np.linalg.norm(p1 - p0)
    u, w = plane_basis(a)
    ph = np.linspace(0.0, 2 * np.pi, seg, endpoint=False)[:, None]
    ring = np.cos(ph) * u + np.sin(ph) * w
    rows = np.stack([p0 + r0 * ring, p1 + r1 * ring])
    return _grid(rows)


def _ring(c, n, r0, r1, seg):
    u, w = plane_basis(n)
    ph = np.linspace(0.0, 2 * np.pi, seg, endpoint=False)[:, None]
    ring = np.cos(ph) * u + np.sin(ph) * w
    rows = np.stack([c + r1 * ring, c + r0 * ring])  # outer row first: front side along n
    return _grid(rows)
