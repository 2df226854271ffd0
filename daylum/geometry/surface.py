"""World-space shape records of the surfaces a Geometry can hit (for light sampling and display).

Every field is float64 and in world coordinates (metres or whatever the scene uses). An
instanced copy keeps the shape of its sub-scene surface and the instance matrix; its world data
are computed on first access and cached.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from daylum.scene.model import material_of

#: surface kinds whose shape is a set of triangles
TRIANGLE_KINDS = ("polygon", "mesh")
#: quadric kinds and the sign of their front side relative to the outward normal
QUADRIC_SIGN = {
    "sphere": 1.0,
    "bubble": -1.0,
    "cone": 1.0,
    "cup": -1.0,
    "cylinder": 1.0,
    "tube": -1.0,
    "ring": 1.0,
}


@dataclass(frozen=True, eq=False)
class Shape:
    """Shape data of one surface in one frame (all arrays float64).

    kind : the primitive type ("polygon", "mesh", "sphere", "bubble", "cone", "cup",
        "cylinder", "tube", "ring").
    triangles : (m, 3, 3) triangle vertices (polygon, mesh), counter-clockwise seen from the
        front, so ``cross(v1 - v0, v2 - v0)`` points to the front side; None for quadrics.
    tri_areas : (m,) triangle areas; tri_normals : (m, 3) unit front normals.
    normal : (3,) unit plane normal of a polygon (Newell normal) or the direction of a ring.
    centre : (3,) sphere or ring centre.
    radius : sphere radius.
    p0, p1 : (3,) axis end points of a cone, cup, cylinder or tube.
    r0, r1 : radii at p0 and p1 (cylinder/tube: both the radius); ring: inner, outer radius.
    area : total surface area.
    """

    kind: str
    area: float
    triangles: np.ndarray | None = None
    tri_areas: np.ndarray | None = None
    tri_normals: np.ndarray | None = None
    normal: np.ndarray | None = None
    centre: np.ndarray | None = None
    radius: float | None = None
    p0: np.ndarray | None = None
    p1: np.ndarray | None = None
    r0: float | None = None
    r1: float | None = None

    def transformed(self, matrix: np.ndarray, scale: float) -> Shape:
        """This shape under ``world = matrix @ local`` (a similarity with uniform ``scale``)."""
        lin = matrix[:3, :3]
        off = matrix[:3, 3]

        def pt(p):
            return None if p is None else p @ lin.T + off

        def vec(v):
            if v is None:
                return None
            w = v @ lin.T
            return w / np.linalg.norm(w, axis=-1, keepdims=True)

        def length(x):
            return None if x is None else x * scale

        tris = pt(self.triangles)
        if tris is not None and np.linalg.det(lin) < 0:
            tris = tris[:, ::-1].copy()  # a mirror keeps the front side, as xform does

        return Shape(
            kind=self.kind,
            area=self.area * scale * scale,
            triangles=tris,
            tri_areas=None if self.tri_areas is None else self.tri_areas * scale * scale,
            tri_normals=vec(self.tri_normals),
            normal=vec(self.normal),
            centre=pt(self.centre),
            radius=length(self.radius),
            p0=pt(self.p0),
            p1=pt(self.p1),
            r0=length(self.r0),
            r1=length(self.r1),
        )


@dataclass(frozen=True, eq=False)
class GeomSurface:
    """One hittable surface of a Geometry: ``Hits.surf`` indexes ``Geometry.surfaces``.

    index : position in ``Geometry.surfaces``.
    surface : the scene Surface (for an instanced copy: the sub-scene's Surface).
    kind : primitive type (see :class:`Shape`).
    material : the effective modifier (``daylum.scene.Modifier``), None for void. An instance
        with a non-void modifier overrides the modifier of every surface it contains; a mesh
        face group named by ``usemtl`` in a void mesh gets that modifier.
    instances : the chain of Instance objects from the top level down (empty at top level).
    matrix : (4, 4) world = matrix @ local for instanced copies, None at top level.
    scale : uniform scale factor of ``matrix`` (1 at top level).
    group : name of the ``usemtl`` face group of a mesh ("" otherwise).
    local : shape in the surface's own file frame (equal to ``shape`` at top level).

    ``shape`` and the forwarding properties (``triangles``, ``tri_areas``, ``tri_normals``,
    ``normal``, ``centre``, ``radius``, ``p0``, ``p1``, ``r0``, ``r1``, ``area``) are in world
    coordinates.
    """

    index: int
    surface: Any
    kind: str
    material: Any
    local: Shape
    instances: tuple = ()
    matrix: np.ndarray | None = None
    scale: float = 1.0
    group: str = ""

    @cached_property
    def shape(self) -> Shape:
        """World-space shape (computed once for instanced copies)."""
        if self.matrix is None:
            return self.local
        return self.local.transformed(self.matrix, self.scale)

    @property
    def id(self) -> str:
        """Identifier of the scene primitive."""
        return self.surface.prim.id

    @property
    def emits(self) -> bool:
        """True when the material at the end of the modifier chain emits (light, glow, ...)."""
        if self.material is None:
            return False
        mat = material_of(self.material)
        return bool(mat is not None and getattr(mat.spec, "emits", False))

    triangles = property(lambda self: self.shape.triangles)
    tri_areas = property(lambda self: self.shape.tri_areas)
    tri_normals = property(lambda self: self.shape.tri_normals)
    normal = property(lambda self: self.shape.normal)
    centre = property(lambda self: self.shape.centre)
    radius = property(lambda self: self.shape.radius)
    p0 = property(lambda self: self.shape.p0)
    p1 = property(lambda self: self.shape.p1)
    r0 = property(lambda self: self.shape.r0)
    r1 = property(lambda self: self.shape.r1)

    @property
    def area(self) -> float:
        """World-space area (without transforming the shape, so it is cheap for copies)."""
        return self.local.area * self.scale * self.scale
