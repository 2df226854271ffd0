"""Build a Geometry from a resolved Scene: triangulate, pack quadric tables, place instances.

Each surface goes through the build step of its type (``daylum.geometry.steps.STEPS``); this
module packs what the steps made into one Embree triangle scene and the quadric tables, and
places the instanced sub-scenes.
"""

from __future__ import annotations

import weakref

import numpy as np

from daylum.geometry import quadrics as q
from daylum.geometry.geometry import Geometry, InstanceGroup
from daylum.geometry.steps import FLIP, STEPS, Parts, polygon_batch, prim_error
from daylum.geometry.surface import GeomSurface, Shape
from daylum.geometry.triangles import TriangleSet

#: surface types that are not geometry (distant sources are directions, not places)
NOT_GEOMETRY = tuple(kind for kind, step in STEPS.items() if step is None)

__all__ = ["FLIP", "NOT_GEOMETRY", "build"]

#: built geometries by scene object (a Geometry is never changed after its build)
_BUILT: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def build(scene) -> Geometry:
    """Geometry of a Scene: one Embree triangle scene + quadric tables + shared instances.

    Built once per scene object: later calls with the same scene return the same Geometry.
    """
    try:
        return _BUILT[scene]
    except (KeyError, TypeError):
        pass
    geom = _build(scene, {}, top=True)
    try:
        _BUILT[scene] = geom
    except TypeError:  # objects without weak references are built every time
        pass
    return geom


def _build(scene, cache: dict, top: bool) -> Geometry:
    parts = Parts(scene, top)
    items = list(scene.surfaces)
    items += [i for i in scene.instances if i.prim.type == "mesh"]
    # a void surface is invisible at top level
    items = [
        s
        for s in items
        if s.prim.type not in NOT_GEOMETRY
        and not (top and s.modifier is None and s.prim.type != "mesh")
    ]
    polygon_batch(parts, items)
    for s in items:
        step = STEPS.get(s.prim.type)
        if step is None:
            raise prim_error(s.prim, "is not a surface type daylum can intersect")
        step(parts, s)
    triangles = _pack_triangles(parts)
    surfaces: list[GeomSurface] = [
        GeomSurface(index=i, surface=sf, kind=k, material=m, local=sh, group=g)
        for i, (sf, k, m, g, sh) in enumerate(parts.pending)
    ]
    quadrics = _pack_quadrics(parts)
    warnings = parts.warnings
    groups = _place_instances(scene, cache, surfaces, warnings)
    return Geometry(surfaces, triangles, quadrics, groups, warnings)


def _pack_triangles(parts: Parts) -> TriangleSet | None:
    """All triangles in one set, each surface's contiguous; fills in the triangle shapes."""
    tri_parts = parts.tri_parts
    batch, poly_surf = parts.batch, parts.polygon_surf
    if parts.polygons and batch.start[-1] > 0:
        # all polygon triangles as one block, in surface order (polygons appear in order)
        kept = np.flatnonzero(poly_surf >= 0)
        per = np.diff(batch.start)
        tri_parts.insert(0, (batch.triangles, np.repeat(poly_surf[kept], per[kept]), None, None))
    if not tri_parts:
        return None
    tris = np.concatenate([p[0] for p in tri_parts])
    surf = np.concatenate(
        [np.full(len(p[0]), p[1]) if np.ndim(p[1]) == 0 else p[1] for p in tri_parts]
    ).astype(np.int32)
    uv = None
    if any(p[2] is not None for p in tri_parts):
        uv = np.concatenate(
            [p[2] if p[2] is not None else np.zeros((len(p[0]), 3, 2)) for p in tri_parts]
        )
    vn = None
    if any(p[3] is not None for p in tri_parts):
        vn = np.concatenate(
            [p[3] if p[3] is not None else np.full((len(p[0]), 3, 3), np.nan) for p in tri_parts]
        )
    order = np.argsort(surf, kind="stable")  # each surface's triangles contiguous
    if np.any(order != np.arange(len(order))):
        tris, surf = tris[order], surf[order]
        uv = None if uv is None else uv[order]
        vn = None if vn is None else vn[order]
    cr = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    ln = np.linalg.norm(cr, axis=1)
    areas = 0.5 * ln
    normals = cr / np.where(ln > 0, ln, 1.0)[:, None]
    del cr
    if vn is not None:  # triangles without vertex normals shade with their own normal
        vn = np.where(np.isnan(vn), normals[:, None, :], vn)
    pending = parts.pending
    bounds = np.searchsorted(surf, np.arange(len(pending) + 1))
    poly_of = {int(i): int(j) for j, i in enumerate(poly_surf) if i >= 0}
    for i in np.flatnonzero(np.diff(bounds)):
        sl = slice(bounds[i], bounds[i + 1])
        j = poly_of.get(int(i))
        pending[i][4] = Shape(
            pending[i][1],
            float(areas[sl].sum()) if j is None else float(batch.area[j]),
            triangles=tris[sl],
            tri_areas=areas[sl],
            tri_normals=normals[sl],
            normal=None if j is None else batch.normal[j],
        )
    return TriangleSet(tris, surf, uv, normals=normals, vertex_normals=vn)


def _pack_quadrics(parts: Parts) -> list:
    """The sphere, cone and ring tables (only those with rows)."""
    quadrics = []
    if parts.spheres:
        c, r, sg, i = zip(*parts.spheres)
        quadrics.append(q.SphereTable(np.array(c), r, sg, i))
    if parts.cones:
        p0, p1, r0, r1, sg, i = zip(*parts.cones)
        quadrics.append(q.ConeTable(np.array(p0), np.array(p1), r0, r1, sg, i))
    if parts.rings:
        c, n, r0, r1, i = zip(*parts.rings)
        quadrics.append(q.RingTable(np.array(c), np.array(n), r0, r1, i))
    return quadrics


def _place_instances(scene, cache: dict, surfaces: list, warnings: list) -> list[InstanceGroup]:
    """Instance groups of the scene's instances (each sub-scene built once, in ``cache``);
    appends the instanced surfaces to ``surfaces`` and the sub-scenes' warnings to
    ``warnings``."""
    placed: dict[int, list] = {}  # sub-geometry key -> [(matrix, offset, lo, hi)]
    for inst in scene.instances:
        if inst.prim.type == "mesh":
            continue
        key = id(inst.scene)
        if key not in cache:
            cache[key] = (inst.scene, _build(inst.scene, cache, top=False))
        sub = cache[key][1]
        if not sub.surfaces:
            continue
        M = np.asarray(inst.transform.matrix, dtype=np.float64)
        scale = float(inst.transform.scale)
        offset = len(surfaces)
        for gs in sub.surfaces:
            surfaces.append(
                GeomSurface(
                    index=len(surfaces),
                    surface=gs.surface,
                    kind=gs.kind,
                    material=inst.modifier if inst.modifier is not None else gs.material,
                    local=gs.local,
                    instances=(inst,) + gs.instances,
                    matrix=M if gs.matrix is None else M @ gs.matrix,
                    scale=scale * gs.scale,
                    group=gs.group,
                )
            )
        lo, hi = _box_under(M, *sub.bounds)
        placed.setdefault(key, []).append((M, offset, lo, hi))
        warnings += [w for w in sub.warnings if w not in warnings]
    groups = []
    for key, rows in placed.items():
        M = np.stack([r[0] for r in rows])
        groups.append(
            InstanceGroup(
                cache[key][1],
                M,
                np.linalg.inv(M),
                np.array([r[1] for r in rows], dtype=np.int64),
                np.stack([r[2] for r in rows]),
                np.stack([r[3] for r in rows]),
            )
        )
    return groups


def _box_under(M, lo, hi):
    corners = np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )
    w = corners @ M[:3, :3].T + M[:3, 3]
    return w.min(axis=0), w.max(axis=0)
