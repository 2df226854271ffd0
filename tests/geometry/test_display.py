"""display_mesh: a drawable triangle mesh whose faces carry the Geometry surface index."""

from __future__ import annotations

import numpy as np
from handmade import box, scene

import daylum.geometry as G


def test_display_mesh_covers_every_surface_with_outward_faces():
    """Tessellated areas approach the closed forms (4 pi r^2, lateral cone area, annulus) and
    faces keep the front side: for a sphere the face normals point away from the centre."""
    sc = scene(
        *box((0, 0, 0), (4, 5, 3)),
        ("sphere", "ball", [1, 1, 1, 0.5]),
        ("bubble", "bub", [3, 3, 1, 0.5]),
        ("cone", "cn", [2, 2, 0, 2, 2, 1, 0.5, 0.2]),
        ("ring", "rg", [2, 4, 2, 0, 0, 1, 0.1, 0.3]),
    )
    g = G.build(sc)
    V, F, S = G.display_mesh(sc, segments=128, geometry=g)
    assert F.max() < len(V) and set(S.tolist()) == set(range(len(g.surfaces)))
    tri = V[F]
    cr = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area = 0.5 * np.linalg.norm(cr, axis=1)
    per = np.bincount(S, weights=area, minlength=len(g.surfaces))
    expected = [s.area for s in g.surfaces]
    np.testing.assert_allclose(per, expected, rtol=2e-3)
    for i, sign in ((6, 1), (7, -1)):
        c = g.surfaces[i].centre
        m = S == i
        out = np.einsum("ij,ij->i", cr[m], tri[m].mean(axis=1) - c)
        assert np.all(sign * out > 0)
    ring = S == 9
    assert np.all(cr[ring][:, 2] > 0)


def test_display_mesh_of_empty_scene():
    V, F, S = G.display_mesh(scene())
    assert V.shape == (0, 3) and F.shape == (0, 3) and S.shape == (0,)


def test_empty_geometry_misses_everything():
    g = G.build(scene())
    h = g.intersect(np.zeros((3, 3)), np.tile([0, 0, 1.0], (3, 1)))
    assert not h.hit.any() and np.all(h.surf == -1) and np.all(np.isinf(h.t))
    assert not g.occluded(np.zeros((3, 3)), np.tile([0, 0, 1.0], (3, 1)), 10.0).any()
    assert g.bounds[0].tolist() == [0, 0, 0]


def test_build_once_per_scene_object():
    """build(scene) twice gives the same Geometry; another scene object gets its own."""
    sc = scene(("sphere", "s", [0, 0, 0, 1]))
    assert G.build(sc) is G.build(sc)
    assert G.build(scene(("sphere", "s", [0, 0, 0, 1]))) is not G.build(sc)


def test_only_the_machinery_a_scene_needs_is_built():
    """Polygons only: no quadric tables, no broad phase; one sphere: no Embree scene at all (a
    slab test, embreex is not even imported)."""
    import subprocess
    import sys

    code = """
import sys
sys.path.insert(0, {here!r})
from handmade import scene
import daylum.geometry as G
g = G.build(scene({spec}))
print(g._tris is None, g._tables == (), g._broad is None or g._broad._scene is None,
      'embreex' in sys.modules)
"""
    from pathlib import Path

    here = str(Path(__file__).parent)
    poly = '("polygon", "p", [0, 0, 0, 1, 0, 0, 0, 1, 0])'
    sph = '("sphere", "s", [0, 0, 0, 1])'
    out = [
        subprocess.run(
            [sys.executable, "-c", code.format(here=here, spec=spec)],
            capture_output=True, text=True, check=True,
        ).stdout.split()
        for spec in (poly, sph)
    ]  # fmt: skip
    assert out[0] == ["False", "True", "True", "True"]
    assert out[1] == ["True", "False", "True", "False"]
