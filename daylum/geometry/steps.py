"""Build steps, one per surface type: a primitive's arguments -> shape records in ``Parts``.

``STEPS`` maps each surface type to its step (``None``: the type is not geometry, as a
``source`` is a direction, not a place). A step checks the real arguments, warns and leaves
out what Radiance leaves out, and adds the surface to the shared ``Parts``: polygons and meshes
as triangles (packed in one block by ``daylum.geometry.build``), quadrics as table rows. A new
surface type is one function here plus one line in ``STEPS``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import chain

import numpy as np

from daylum.errors import SceneError
from daylum.geometry.objfile import read_obj
from daylum.geometry.surface import QUADRIC_SIGN, Shape
from daylum.geometry.triangulate import TriangulatedBatch, triangulate_batch
from daylum.rad.transform import Transform
from daylum.scene.meshnames import mesh_file, modifier_named

#: the kind a negative radius turns a quadric into
FLIP = {"sphere": "bubble", "bubble": "sphere", "cylinder": "tube", "tube": "cylinder"}


def prim_error(prim, msg: str) -> SceneError:
    """``file:line: type 'id' msg`` for one primitive."""
    return SceneError(f"{prim.type} '{prim.id}' {msg}", prim.file, prim.line)


def real_args(prim, count: int) -> np.ndarray:
    """The (count,) float64 real arguments of a primitive, checked for count and finiteness."""
    r = np.asarray(prim.rargs, dtype=np.float64)
    if len(r) != count:
        raise prim_error(prim, f"needs {count} real arguments, got {len(r)}")
    if not np.all(np.isfinite(r)):
        raise prim_error(prim, "has a real argument that is not a finite number")
    return r


@dataclass
class Parts:
    """What the steps of one (sub-)scene have added so far.

    pending : per surface [surface, kind, material, group, shape]; triangle shapes are filled
        in at the end, from one block over all triangles.
    tri_parts : (triangles (m, 3, 3), surface number(s), uv or None, vertex normals or None).
    spheres, cones, rings : quadric table rows (the last item is the surface number).
    batch : every polygon of the scene triangulated at once (``polygon_batch``); polygon_surf
        the surface number of each polygon (-1: left out); polygon_next the next polygon's index.
    """

    scene: object
    top: bool
    warnings: list[SceneError] = field(default_factory=list)
    pending: list[list] = field(default_factory=list)
    tri_parts: list[tuple] = field(default_factory=list)
    spheres: list[tuple] = field(default_factory=list)
    cones: list[tuple] = field(default_factory=list)
    rings: list[tuple] = field(default_factory=list)
    polygons: list[np.ndarray] = field(default_factory=list)
    batch: TriangulatedBatch | None = None
    notes: dict = field(default_factory=dict)
    polygon_surf: np.ndarray | None = None
    polygon_next: int = 0

    def add(self, surface, kind, shape, group="", material=None) -> int:
        """Number of a new surface (its modifier unless ``material`` is given)."""
        mat = surface.modifier if material is None else material
        self.pending.append([surface, kind, mat, group, shape])
        return len(self.pending) - 1

    def warn(self, prim, msg: str) -> None:
        self.warnings.append(prim_error(prim, msg))


def polygon_batch(parts: Parts, items) -> None:
    """Check and triangulate every polygon among ``items`` in one batch (before the steps)."""
    poly_items = [s for s in items if s.prim.type == "polygon"]
    if poly_items:
        lens = np.array([len(s.prim.rargs) for s in poly_items])
        bad = np.flatnonzero((lens < 9) | (lens % 3 != 0))
        if len(bad):
            prim = poly_items[bad[0]].prim
            raise prim_error(prim, f"needs 3n (n >= 3) real arguments, got {lens[bad[0]]}")
        flat = np.fromiter(
            chain.from_iterable(s.prim.rargs for s in poly_items), float, int(lens.sum())
        )
        ends = np.cumsum(lens)
        if not np.all(np.isfinite(flat)):
            k = int(np.searchsorted(ends, np.flatnonzero(~np.isfinite(flat))[0], side="right"))
            raise prim_error(poly_items[k].prim, "has a real argument that is not a finite number")
        parts.polygons = [flat[b - n : b].reshape(-1, 3) for b, n in zip(ends, lens)]
    parts.batch = triangulate_batch(parts.polygons)
    parts.notes = dict(parts.batch.notes)
    parts.polygon_surf = np.full(len(parts.polygons), -1, dtype=np.int64)


def polygon(parts: Parts, s) -> None:
    """A polygon: its triangles come from the batch; one with none left is left out."""
    k = parts.polygon_next
    parts.polygon_next += 1
    if k in parts.notes:
        parts.warn(s.prim, parts.notes[k])
    if parts.batch.start[k + 1] > parts.batch.start[k]:
        parts.polygon_surf[k] = parts.add(s, "polygon", None)


def sphere(parts: Parts, s) -> None:
    """A sphere or bubble: centre and radius (a negative radius turns it inside out)."""
    prim = s.prim
    kind = prim.type
    r = real_args(prim, 4)
    rad = float(r[3])
    if rad == 0:
        parts.warn(prim, "has zero radius; left out (as Radiance does)")
        return
    if rad < 0:
        # Radiance's rule: a negative radius turns the surface inside out
        kind = FLIP[kind]
        rad = -rad
        parts.warn(prim, f"has a negative radius: taken as a {kind}")
    shape = Shape(kind, 4 * np.pi * rad * rad, centre=r[:3].copy(), radius=rad)
    parts.spheres.append((r[:3], rad, QUADRIC_SIGN[kind], parts.add(s, kind, shape)))


def cone(parts: Parts, s) -> None:
    """A cone or cup: two axis end points and their radii."""
    r = real_args(s.prim, 8)
    _axis_surface(parts, s, s.prim.type, r, float(r[6]), float(r[7]))


def cylinder(parts: Parts, s) -> None:
    """A cylinder or tube: two axis end points and one radius (negative: inside out)."""
    prim = s.prim
    kind = prim.type
    r = real_args(prim, 7)
    r0 = r1 = float(r[6])
    if r0 < 0:
        kind = FLIP[kind]
        r0 = r1 = -r0
        parts.warn(prim, f"has a negative radius: taken as a {kind}")
    _axis_surface(parts, s, kind, r, r0, r1)


def _axis_surface(parts: Parts, s, kind: str, r: np.ndarray, r0: float, r1: float) -> None:
    """The cone-table row shared by cones, cups, cylinders and tubes."""
    prim = s.prim
    p0, p1 = r[0:3].copy(), r[3:6].copy()
    length = float(np.linalg.norm(p1 - p0))
    if length == 0:
        parts.warn(prim, "has a zero-length axis; left out (as Radiance does)")
        return
    if r0 < 0 or r1 < 0 or (r0 == 0 and r1 == 0):
        parts.warn(prim, f"has illegal radii {r0:g} {r1:g}; left out")
        return
    area = float(np.pi * (r0 + r1) * np.hypot(length, r1 - r0))
    i = parts.add(s, kind, Shape(kind, area, p0=p0, p1=p1, r0=r0, r1=r1))
    parts.cones.append((p0, p1, r0, r1, QUADRIC_SIGN[kind], i))


def ring(parts: Parts, s) -> None:
    """A ring: centre, direction and the inner and outer radii (in either order)."""
    prim = s.prim
    r = real_args(prim, 8)
    d = r[3:6]
    dl = float(np.linalg.norm(d))
    if dl == 0:
        parts.warn(prim, "has a zero direction; left out (as Radiance does)")
        return
    r0, r1 = sorted((float(r[6]), float(r[7])))  # Radiance swaps them too
    if r0 < 0 or r1 == r0:
        parts.warn(prim, f"has illegal radii {r[6]:g} {r[7]:g}; left out")
        return
    area = float(np.pi * (r1 * r1 - r0 * r0))
    shape = Shape("ring", area, centre=r[:3].copy(), normal=d / dl, r0=r0, r1=r1)
    parts.rings.append((r[:3], d / dl, r0, r1, parts.add(s, "ring", shape)))


def mesh(parts: Parts, s) -> None:
    """A mesh: one surface per face group of its .obj file, bound to its modifier (a void
    mesh binds each group to the modifier its ``usemtl`` name names)."""
    prim = s.prim
    for name, tris, uv, vn in mesh_groups(s, parts.scene):
        material = s.modifier
        if material is None and name:
            material = modifier_named(parts.scene, name, prim)
            if material is None:
                parts.warn(
                    prim,
                    f"face group '{name}' names no modifier defined in the scene: taken as void",
                )
        if material is None and parts.top:
            continue  # void at top level: invisible, like any void surface
        i = parts.add(s, "mesh", None, group=name, material=material)
        parts.tri_parts.append((tris, i, uv, vn))


#: surface type -> build step (None: not geometry; distant sources are directions)
STEPS = {
    "polygon": polygon,
    "sphere": sphere,
    "bubble": sphere,
    "cone": cone,
    "cup": cone,
    "cylinder": cylinder,
    "tube": cylinder,
    "ring": ring,
    "mesh": mesh,
    "source": None,
}


def mesh_groups(s, scene):
    """(usemtl name, triangles (m, 3, 3), uv or None, vertex normals or None) of a mesh."""
    prim = s.prim
    if not prim.sargs:
        raise prim_error(prim, "needs a mesh file as its first string argument")
    path = mesh_file(prim.sargs[0], prim, scene)
    groups = read_obj(path, file=prim.file, line=prim.line)
    M = None
    if len(prim.sargs) > 1:
        try:
            M = np.asarray(Transform.parse(list(prim.sargs[1:])).matrix, dtype=np.float64)
        except SceneError as exc:
            raise prim_error(prim, f"has a bad transform: {exc.message}") from None
    for g in groups:
        tris, uv, vn = g.triangles, g.uv, g.normals
        if M is not None:
            lin = M[:3, :3]
            tris = tris @ lin.T + M[:3, 3]
            if vn is not None:
                vn = vn @ lin.T
                vn = vn / np.linalg.norm(vn, axis=-1, keepdims=True)
            if np.linalg.det(lin) < 0:
                # a mirror keeps the front side (as xform does): reverse the corner order
                tris = tris[:, ::-1].copy()
                uv = None if uv is None else uv[:, ::-1].copy()
                vn = None if vn is None else vn[:, ::-1].copy()
        yield g.material, tris, uv, vn


