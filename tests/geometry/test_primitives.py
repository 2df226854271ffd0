"""Exact hit distances and normals of every primitive type against closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from handmade import scene

import daylum.geometry as G


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def random_dirs(n, seed=0):
    d = np.random.default_rng(seed).normal(size=(n, 3))
    return unit(d)


def test_polygon_hit_distance_and_normal():
    """Square z=1 counter-clockwise from +z: t = (1 - oz)/dz, N = +z (right-hand rule)."""
    g = G.build(scene(("polygon", "sq", [0, 0, 1, 2, 0, 1, 2, 2, 1, 0, 2, 1])))
    rng = np.random.default_rng(1)
    o = np.column_stack([rng.uniform(0.1, 1.9, 500), rng.uniform(0.1, 1.9, 500), np.zeros(500)])
    d = unit(
        np.column_stack(
            [rng.uniform(-0.05, 0.05, 500), rng.uniform(-0.05, 0.05, 500), np.ones(500)]
        )
    )
    h = g.intersect(o, d)
    t = 1.0 / d[:, 2]
    P = o + t[:, None] * d
    inside = (P[:, 0] > 0) & (P[:, 0] < 2) & (P[:, 1] > 0) & (P[:, 1] < 2)
    assert np.array_equal(h.hit, inside)
    np.testing.assert_allclose(h.t[inside], t[inside], rtol=1e-13)
    np.testing.assert_allclose(h.P[inside], P[inside], atol=1e-13)
    assert np.all(h.N[inside] == [0, 0, 1])
    assert np.all(h.surf[inside] == 0) and np.all(h.surf[~inside] == -1)


@pytest.mark.parametrize("kind,sign", [("sphere", 1.0), ("bubble", -1.0)])
def test_sphere_and_bubble(kind, sign):
    """|o + t d - c| = r: t = -b -/+ sqrt(b^2 - |o-c|^2 + r^2), b = d.(o-c); N = +-(P-c)/r."""
    c, r = np.array([1.0, -2.0, 0.5]), 0.75
    g = G.build(scene((kind, "s", [*c, r])))
    n = 2000
    d = random_dirs(n)
    # from outside, aimed near the sphere
    o = c + np.array([3.0, 0.4, -0.2]) + 0.1 * random_dirs(n, 2)
    aim = unit(c + 0.9 * r * random_dirs(n, 3) - o)
    b = np.einsum("ij,ij->i", aim, o - c)
    disc = b * b - np.einsum("ij,ij->i", o - c, o - c) + r * r
    h = g.intersect(o, aim)
    assert np.all(disc > 0) and np.all(h.hit)
    np.testing.assert_allclose(h.t, -b - np.sqrt(disc), rtol=1e-12)
    np.testing.assert_allclose(h.N, sign * (h.P - c) / r, atol=1e-12)
    # from the centre every ray hits at t = r
    h = g.intersect(np.tile(c, (n, 1)), d)
    np.testing.assert_allclose(h.t, r, rtol=1e-14)
    np.testing.assert_allclose(h.N, sign * d, atol=1e-12)


@pytest.mark.parametrize("kind,sign", [("cylinder", 1.0), ("tube", -1.0)])
def test_cylinder_and_tube(kind, sign):
    """Axis z from 0 to 2, radius 0.5: from the axis, t = r / sqrt(dx^2 + dy^2) while 0<z<2."""
    g = G.build(scene((kind, "c", [0, 0, 0, 0, 0, 2, 0.5])))
    d = random_dirs(3000, 5)
    o = np.tile([0.0, 0.0, 1.0], (3000, 1))
    h = g.intersect(o, d)
    t = 0.5 / np.hypot(d[:, 0], d[:, 1])
    z = 1.0 + t * d[:, 2]
    ok = (z > 0) & (z < 2)
    assert np.array_equal(h.hit, ok)
    np.testing.assert_allclose(h.t[ok], t[ok], rtol=1e-13)
    radial = unit(h.P[ok] * [1, 1, 0])
    np.testing.assert_allclose(h.N[ok], sign * radial, atol=1e-12)


@pytest.mark.parametrize("kind,sign", [("cone", 1.0), ("cup", -1.0)])
def test_cone_and_cup(kind, sign):
    """Cone apex-down, r = z/2 for 0<z<2 (p0 = origin, r0 = 0, r1 = 1); from (0,0,1) horizontal
    rays hit at t = 0.5; the outward normal is (radial - k z_hat)/sqrt(1+k^2), k = 0.5."""
    g = G.build(scene((kind, "k", [0, 0, 0, 0, 0, 2, 0, 1])))
    phi = np.linspace(0, 2 * np.pi, 100, endpoint=False)
    d = np.column_stack([np.cos(phi), np.sin(phi), np.zeros(100)])
    h = g.intersect(np.tile([0.0, 0, 1], (100, 1)), d)
    np.testing.assert_allclose(h.t, 0.5, rtol=1e-13)
    nexp = unit(d - 0.5 * np.array([0, 0, 1.0]))
    np.testing.assert_allclose(h.N, sign * nexp, atol=1e-12)
    # rays aimed from outside at points on the surface hit them at exactly that distance
    zs = np.linspace(0.2, 1.8, 50)
    target = np.column_stack([zs / 2, np.zeros(50), zs])
    o = target + np.array([3.0, 0.5, 0.3])
    dist = np.linalg.norm(target - o, axis=1)
    h = g.intersect(o, (target - o) / dist[:, None])
    np.testing.assert_allclose(h.t, dist, rtol=1e-12)


def test_ring():
    """Ring centre (1,1,1), direction +z, radii 0.2..0.5: t = (1 - oz)/dz where 0.2<rho<0.5."""
    g = G.build(scene(("ring", "r", [1, 1, 1, 0, 0, 1, 0.2, 0.5])))
    rng = np.random.default_rng(3)
    o = np.column_stack([rng.uniform(0.3, 1.7, 4000), rng.uniform(0.3, 1.7, 4000), np.zeros(4000)])
    d = unit(
        np.column_stack([rng.uniform(-0.1, 0.1, 4000), rng.uniform(-0.1, 0.1, 4000), np.ones(4000)])
    )
    h = g.intersect(o, d)
    t = 1.0 / d[:, 2]
    P = o + t[:, None] * d
    rho = np.hypot(P[:, 0] - 1, P[:, 1] - 1)
    ok = (rho > 0.2) & (rho < 0.5)
    assert np.array_equal(h.hit, ok)
    np.testing.assert_allclose(h.t[ok], t[ok], rtol=1e-13)
    assert np.all(h.N[ok] == [0, 0, 1])
    # seen from above the front side is away from the viewer
    h2 = g.intersect(np.array([[1.35, 1, 5]]), np.array([[0, 0, -1.0]]))
    assert h2.hit[0] and h2.t[0] == pytest.approx(4.0, rel=1e-14) and h2.N[0, 2] == 1.0


def test_nearest_of_mixed_primitives_and_tmin_tmax():
    """Sphere in front of a polygon: nearest is the sphere; tmin past it gives the polygon."""
    g = G.build(
        scene(
            ("polygon", "wall", [-5, -5, 10, 5, -5, 10, 5, 5, 10, -5, 5, 10]),
            ("sphere", "ball", [0, 0, 5, 1]),
        )
    )
    o = np.zeros((3, 3))
    d = np.tile([0, 0, 1.0], (3, 1))
    h = g.intersect(o, d, tmin=np.array([0.0, 4.5, 6.5]), tmax=np.array([np.inf, np.inf, 9.0]))
    assert h.surf.tolist() == [1, 1, -1]
    np.testing.assert_allclose(h.t[:2], [4.0, 6.0])
    h = g.intersect(o, d, tmin=6.5)
    assert h.surf.tolist() == [0, 0, 0] and np.allclose(h.t, 10.0)
    occ = g.occluded(o, d, tmax=np.array([3.9, 4.1, 11.0]))
    assert occ.tolist() == [False, True, True]


def test_occluded_excludes_the_end_point():
    """A shadow ray to a point exactly on a surface is not blocked by that surface."""
    g = G.build(
        scene(
            ("polygon", "lamp", [0, 0, 3, 1, 0, 3, 1, 1, 3, 0, 1, 3]),
            ("sphere", "globe", [5, 5, 5, 1]),
        )
    )
    rng = np.random.default_rng(4)
    target = np.column_stack([rng.uniform(0, 1, 200), rng.uniform(0, 1, 200), np.full(200, 3.0)])
    o = np.column_stack([rng.uniform(-3, 3, 200), rng.uniform(-3, 3, 200), np.zeros(200)])
    v = target - o
    dist = np.linalg.norm(v, axis=1)
    assert not g.occluded(o, v / dist[:, None], dist).any()
    on_sphere = np.array([5, 5, 5.0]) + unit(rng.normal(size=(200, 3))) * 1.0
    o2 = np.array([5, 5, 5.0]) + 3 * unit(on_sphere - 5)
    v2 = on_sphere - o2
    d2 = np.linalg.norm(v2, axis=1)
    assert not g.occluded(o2, v2 / d2[:, None], d2).any()
    assert g.occluded(o2, v2 / d2[:, None], d2 + 0.01).all()


def test_every_surface_type_of_the_registry_has_a_build_step():
    """The build table (type -> step) and the registry's surface types are the same set: a
    surface type added to the registry without a build step (or the reverse) fails here."""
    from daylum.geometry.steps import STEPS
    from daylum.scene.registry import TYPES

    surfaces = {name for name, spec in TYPES.items() if spec.role == "surface"}
    assert set(STEPS) == surfaces
    assert [k for k, step in STEPS.items() if step is None] == ["source"]
