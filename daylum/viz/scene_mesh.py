"""Scene geometry for drawing: triangles grouped by what they are made of.

Triangles come from ``daylum.geometry.display_mesh(scene)`` (with ``daylum.geometry.build``
for the effective material of every surface, instanced copies included). Each surface is
classed by the type of its material:

- ``window``: glass, dielectric, interface, trans, trans2, transfunc, transdata, illum, prisms;
- ``light``: light, glow, spotlight (emitters that are drawn);
- ``skip``: antimatter, void surfaces, and ``source`` primitives (distant: sun and sky);
- ``opaque``: everything else (walls, floor, furniture).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from daylum.geometry import build, display_mesh
from daylum.scene import load

WINDOW_TYPES = frozenset({
    "glass", "dielectric", "interface", "trans", "trans2", "transfunc", "transdata",
    "transpict", "illum", "prism1", "prism2", "BSDF", "aBSDF",
})
LIGHT_TYPES = frozenset({"light", "glow", "spotlight"})
SKIP_TYPES = frozenset({"antimatter"})


@dataclass(frozen=True)
class SceneMesh:
    """Triangles of a scene for drawing.

    vertices : (m, 3) float, metres.
    faces : (k, 3) int indices into vertices.
    kind : (k,) str "opaque", "window" or "light" per triangle.
    source : where the triangles came from ("daylum.geometry.display_mesh").
    """

    vertices: np.ndarray
    faces: np.ndarray
    kind: np.ndarray
    source: str

    def select(self, kind: str) -> tuple[np.ndarray, np.ndarray]:
        """(vertices, faces) of the triangles of one kind (faces re-indexed)."""
        f = self.faces[self.kind == kind]
        used, inv = np.unique(f.ravel(), return_inverse=True)
        return self.vertices[used], inv.reshape(-1, 3)


def surface_kind(surface) -> str:
    """'opaque', 'window', 'light' or 'skip' for one scene surface."""
    return _kind_of(getattr(getattr(surface, "prim", None), "type", ""),
                    getattr(surface, "modifier", None))


def _kind_of(prim_type: str, material) -> str:
    if prim_type == "source":
        return "skip"
    mtype = getattr(getattr(material, "prim", None), "type", None)
    if mtype is None or mtype in SKIP_TYPES:
        return "skip"
    if mtype in WINDOW_TYPES:
        return "window"
    if mtype in LIGHT_TYPES:
        return "light"
    return "opaque"


def scene_mesh(scene) -> SceneMesh:
    """Triangles of ``scene`` with a kind per triangle (see the module docstring)."""
    # display_mesh's surface index points into build(scene).surfaces (instanced copies
    # included), whose ``material`` is the effective modifier.
    geom = build(scene)
    vertices, faces, surf = display_mesh(scene, geometry=geom)
    kinds = [_kind_of(gs.kind, gs.material) for gs in geom.surfaces]
    source = "daylum.geometry.display_mesh"
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    surf = np.asarray(surf, dtype=np.int64)
    table = np.array(kinds or ["skip"], dtype=object)
    kind = table[surf] if len(surf) else np.zeros(0, dtype=object)
    keep = kind != "skip"
    return SceneMesh(vertices, faces[keep], kind[keep].astype(str), source)


def load_scene_mesh(paths: list[str]) -> SceneMesh:
    """Load scene files with daylum.scene and return their drawing mesh."""
    return scene_mesh(load(*paths))
