"""Warnings about a resolved scene and what a trace of it would leave out (``--explain``).

Warnings: modifiers defined and never used, degenerate or non-planar polygons, surfaces whose
modifier chain does not reach a material, instance files used only once. At most
``PER_KIND`` warnings of each kind are listed one by one; the rest are counted.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from daylum.errors import SceneError
from daylum.rad.search import LIB_DIR
from daylum.scene.geometry_stats import polygon_groups, polygon_quality, surface_bounds
from daylum.scene.geometry_stats import transformed_bounds as _tb
from daylum.scene.meshnames import mesh_file, modifier_named, usemtl_names
from daylum.scene.model import Modifier, Scene, material_of

PER_KIND = 20
#: surfaces a local light source can be (daylum.lights.local.SAMPLEABLE; distant: source)
SOURCE_SHAPES = frozenset(("polygon", "sphere", "ring", "cylinder", "mesh", "source"))
#: shapes daylum samples as light sources although real Radiance refuses them as emitters
DAYLUM_ONLY_SOURCES = frozenset(("cone", "cup", "tube"))


#: polygons checked at a time (bounds the memory of the vertex arrays and their temporaries)
CHUNK = 1 << 15


def polygons_by_count(scene: Scene, chunk: int | None = None):
    """Polygon groups of the scene's own surfaces: (n, surface indices, (k, n, 3)) triples,
    for ``chunk`` polygons at a time (all at once by default), by vertex count in order of
    first appearance within each chunk.

    Not kept: the vertex arrays would double the memory of a large scene's polygons for as
    long as the scene lives; :func:`scene_warnings` keeps only their bounds."""
    polys = [s for s in scene.surfaces if s.prim.type == "polygon"]
    size = chunk or max(len(polys), 1)
    for a in range(0, len(polys), size):
        part = polys[a:a + size]
        for n, (idx, v) in polygon_groups([s.prim for s in part]).items():
            yield n, [part[i].index for i in idx], v


def _polygon_warnings(scene: Scene) -> tuple[list, list]:
    """Degenerate and non-planar polygons, in order of vertex count (by first appearance)
    then of surface; keeps the polygons' bounds for :func:`scene_bounds`."""
    degenerate, nonplanar = [], []
    rank: dict[int, int] = {}
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for n, idx, v in polygons_by_count(scene, CHUNK):
        r = rank.setdefault(n, len(rank))
        lo = np.minimum(lo, v.min(axis=(0, 1)))
        hi = np.maximum(hi, v.max(axis=(0, 1)))
        area, dev, size, bad = polygon_quality(v)
        tiny = area <= 1e-12 * np.maximum(size * size, 1e-300)
        if n < 3:
            tiny[:] = True
        for k in np.flatnonzero(tiny):
            p = scene.surfaces[idx[k]].prim
            degenerate.append((r, idx[k], SceneError(
                f"polygon '{p.id}' is degenerate (zero area): it will never be hit",
                p.file, p.line)))
        for k in np.flatnonzero(bad & ~tiny):
            p = scene.surfaces[idx[k]].prim
            nonplanar.append((r, idx[k], SceneError(
                f"polygon '{p.id}' is not planar: a vertex is {dev[k]:.3g} off its plane "
                f"({100 * dev[k] / size[k]:.2g}% of its size)", p.file, p.line)))
    object.__setattr__(scene, "_polygon_bounds", (lo, hi) if rank else None)
    return ([e for _, _, e in sorted(degenerate, key=_first2)],
            [e for _, _, e in sorted(nonplanar, key=_first2)])


def _first2(item: tuple) -> tuple:
    return item[0], item[1]


def used_modifiers(scene: Scene) -> set[int]:
    """ids of modifiers reachable from a surface or instance (chains, references, aliases)."""
    used: set[int] = set()
    direct = {s.modifier for s in scene.surfaces}
    direct.update(i.modifier for i in scene.instances)
    for mods, _ in void_mesh_materials(scene).values():
        direct.update(mods)
    direct.discard(None)
    stack: list[Modifier] = list(direct)
    while stack:
        m = stack.pop()
        if id(m) in used:
            continue
        used.add(id(m))
        if m.modifier is not None:
            stack.append(m.modifier)
        stack.extend(r for r in m.refs if r is not None)
        orig = m.__dict__.get("_alias_of")
        if orig is not None:
            stack.append(orig)
    return used


def void_mesh_materials(scene: Scene) -> dict[int, tuple[list, bool]]:
    """For each void ``mesh`` surface (by id): the modifiers its ``usemtl`` face groups bind
    to (as the trace binds them, daylum.geometry.build) and whether every group has one.
    Cached; a mesh file that cannot be read gives ([], False) (its error is reported by the
    loader or the build)."""
    cached = scene.__dict__.get("_void_mesh_materials")
    if cached is not None:
        return cached
    cached = {}
    for s in scene.surfaces:
        if s.prim.type != "mesh" or s.modifier is not None:
            continue
        try:
            if not s.prim.sargs:
                raise SceneError("mesh without a file")
            names = usemtl_names(mesh_file(s.prim.sargs[0], s.prim, scene))
        except (SceneError, OSError):
            cached[id(s)] = ([], False)
            continue
        mods = [modifier_named(scene, n, s.prim) if n else None for n in names]
        cached[id(s)] = ([m for m in mods if m is not None],
                         bool(mods) and all(m is not None for m in mods))
    object.__setattr__(scene, "_void_mesh_materials", cached)
    return cached


def _capped(out: list, items: list, what: str, kind: str) -> None:
    if len(items) > PER_KIND:
        items = items[:PER_KIND] + [SceneError(f"... and {len(items) - PER_KIND} more {what}")]
    for w in items:
        w.kind = kind  # "modifiers", "geometry" or "instances": see summary.py
    out.extend(items)


def scene_warnings(scene: Scene) -> list:
    """Warnings for one scene (sub-scenes carry their own)."""
    out: list = []
    used = used_modifiers(scene)
    unused = [SceneError(f"{m.prim.type} '{m.prim.id}' is defined but never used",
                         m.prim.file, m.prim.line)
              for m in scene.modifiers if id(m) not in used]
    _capped(out, unused, "modifiers defined but never used", "modifiers")

    degenerate, nonplanar = _polygon_warnings(scene)
    _capped(out, degenerate, "degenerate polygons", "geometry")
    _capped(out, nonplanar, "non-planar polygons", "geometry")

    nomat = []
    direct = {s.modifier for s in scene.surfaces}
    lacking = {id(m) for m in direct if m is None or material_of(m) is None}
    for s in scene.surfaces if lacking else ():
        if id(s.modifier) not in lacking:
            continue
        if s.modifier is None and not void_mesh_materials(scene).get(id(s), ([], False))[1]:
            nomat.append(SceneError(f"{s.prim.type} '{s.prim.id}' has modifier void: it is "
                                    "invisible", s.prim.file, s.prim.line))
    nomat += black_surfaces(scene)
    ids = None
    for m in scene.modifiers:  # mist names light-source surfaces (as rtrace, unknown: ignored)
        if m.prim.type == "mist" and m.prim.sargs:
            ids = {x.prim.id for x in scene.surfaces} if ids is None else ids
            for name in m.prim.sargs:
                if name not in ids:
                    nomat.append(SceneError(f"mist '{m.prim.id}' names source '{name}', which "
                                            "is no surface of the scene: ignored",
                                            m.prim.file, m.prim.line))
    nomat.sort(key=lambda e: (str(e.file), e.line or 0))
    _capped(out, nomat, "surfaces without a material", "modifiers")

    counts = Counter(id(i.scene) for i in scene.instances)
    once = [SceneError(f"instance '{i.prim.id}': '{i.prim.sargs[0]}' is instanced only once "
                       "(an !xform of the file does the same with less overhead)",
                       i.prim.file, i.prim.line)
            for i in scene.instances if counts[id(i.scene)] == 1]
    _capped(out, once, "files instanced once", "instances")
    return out


def black_surfaces(scene: Scene) -> list[SceneError]:
    """Surfaces (sources too) whose modifier chain ends in patterns with no material: rtrace
    lets rays through them (a source is black), and so does daylum."""
    out = []
    for s in scene.surfaces:
        if s.modifier is not None and material_of(s.modifier) is None:
            chain = " -> ".join(f"{m.prim.type} '{m.prim.id}'" for m in s.modifier.chain())
            out.append(SceneError(f"{s.prim.type} '{s.prim.id}': its modifier chain "
                                  f"({chain} -> void) has no material: "
                                  f"{'black' if s.prim.type == 'source' else 'invisible'}, as "
                                  "in rtrace", s.prim.file, s.prim.line))
    return out


def scene_bounds(scene: Scene):
    """(lo (3,), hi (3,)) of every finite surface, instances included, or None (cached)."""
    if "_bounds" in scene.__dict__:
        return scene.__dict__["_bounds"]
    others = [s.prim for s in scene.surfaces if s.prim.type != "polygon"]
    if "_polygon_bounds" not in scene.__dict__:
        _polygon_warnings(scene)
    pb = scene.__dict__["_polygon_bounds"]
    # the polygons' bounds as one group of one two-vertex "polygon" (lo, hi)
    b = surface_bounds(others, {} if pb is None else {2: ([], np.stack(pb)[None])})
    lo = np.full(3, np.inf) if b is None else b[0]
    hi = np.full(3, -np.inf) if b is None else b[1]
    for inst in scene.instances:
        sb = scene_bounds(inst.scene)
        if sb is not None:
            a, z = _tb(sb[0], sb[1], inst.transform)
            lo, hi = np.minimum(lo, a), np.maximum(hi, z)
    res = (lo, hi) if np.all(np.isfinite(lo)) else None
    object.__setattr__(scene, "_bounds", res)
    return res


def explain(scene: Scene) -> list[str]:
    """What a trace of this scene leaves out, and why (one sentence per item)."""
    out: list[str] = []
    used = used_modifiers(scene)
    unused = [m for m in scene.modifiers if id(m) not in used]
    for m in unused:
        out.append(f"{m.prim.file}:{m.prim.line}: {m.prim.type} '{m.prim.id}' is left out: no "
                   "surface uses it (directly, through a chain, an alias or a mixture)")
    # files named only by unused modifiers are never read or compiled
    users: dict[str, list[Modifier]] = {}
    for m in scene.modifiers:
        for f, kind in zip(m.files, m.spec.file_kinds):
            if f is not None:
                users.setdefault(f"{kind}:{f}", []).append(m)
    for key, ms in users.items():
        kind, path = key.split(":", 1)
        if all(id(m) not in used for m in ms):
            verb = "compiled" if kind == "cal" else "read"
            names = ", ".join(f"'{m.prim.id}'" for m in ms[:5])
            out.append(f"{path}: never {verb}: only unused modifiers name it ({names})")
    glow_on: dict[int, set[str]] = {}
    for m in {s.modifier for s in scene.surfaces} - {None}:
        mat = material_of(m)
        if mat is not None and mat.prim.type == "glow":
            glow_on.setdefault(id(mat), set())
    for s in scene.surfaces:
        mat = material_of(s.modifier)
        if mat is not None and id(mat) in glow_on:
            glow_on[id(mat)].add("distant" if s.prim.type == "source" else "local")
    for m in scene.modifiers:
        if id(m) not in glow_on or len(m.prim.rargs) != 4:
            continue
        r, where = m.prim.rargs[3], f"{m.prim.file}:{m.prim.line}: glow '{m.prim.id}'"
        if r < 0:
            out.append(f"{where} has maxrad < 0: it lights nothing (no light-source entry, "
                       "no sky map) and is only seen")
        elif r == 0 and "local" in glow_on[id(m)]:
            out.append(f"{where} has maxrad 0: its surfaces are not sampled as light sources "
                       "(never shadow-tested); they still light the scene through "
                       "interreflection")
    for s in scene.surfaces:
        if s.modifier is None:
            out.append(f"{s.prim.file}:{s.prim.line}: {s.prim.type} '{s.prim.id}' is left out: "
                       "its modifier is void")
        elif material_of(s.modifier) is None:
            out.append(f"{s.prim.file}:{s.prim.line}: {s.prim.type} '{s.prim.id}' is left out: "
                       "its modifier chain has no material (rtrace lets rays through it too)")

    for m in scene.modifiers:
        for f, kind in zip(m.files, m.spec.file_kinds):
            if kind == "font" and f is not None and f.name == "helvet.fnt" and \
                    f.resolve().parent == LIB_DIR.resolve():
                out.append(f"{m.prim.file}:{m.prim.line}: {m.prim.type} '{m.prim.id}' draws "
                           "daylum's own block font: daylum/lib/helvet.fnt only bears "
                           "Radiance's file name; Radiance's glyphs are used when its library "
                           "comes first on the search path (-p DIR, DAYLUM_PATH or RAYPATH)")
    odd = [s for s in scene.surfaces if s.prim.type not in SOURCE_SHAPES]
    for s in odd:
        mat = material_of(s.modifier)
        if mat is None or mat.prim.type not in ("light", "spotlight", "illum") and not (
                mat.prim.type == "glow" and len(mat.prim.rargs) == 4 and mat.prim.rargs[3] > 0):
            continue
        where = f"{s.prim.file}:{s.prim.line}: {s.prim.type} '{s.prim.id}' ({mat.prim.type})"
        if s.prim.type in DAYLUM_ONLY_SOURCES:
            out.append(f"{where} is sampled as a light source by daylum; real Radiance refuses "
                       "this shape as an emitter ('illegal material')")
        elif s.prim.type == "bubble" and mat.prim.type != "spotlight":
            out.append(f"{where} is not sampled as a light source: a bubble surrounds every "
                       "point that sees it, so scattered rays find it (no noise)")
        else:
            out.append(f"{where} is not sampled as a light source; it is still seen and "
                       "lights the scene through interreflection")
    emit_used = {id(m) for m in scene.modifiers if m.spec.emits and id(m) in used}
    for m in scene.modifiers:
        if m.spec.emits and id(m) not in emit_used:
            out.append(f"{m.prim.file}:{m.prim.line}: {m.prim.type} '{m.prim.id}' makes no light "
                       "source: no surface uses it")
    return out
