"""Emitting cones, cups, cylinders, tubes, bubbles and curved meshes sampled directly.

Real Radiance refuses light/illum/spotlight/glow (maxrad != 0) on cones, cups, tubes and
bubbles ("illegal material"), so the answers here are closed forms or numerical quadrature of
E = integral of L cos(x) cos(y) / d^2 dA over the visible front of the surface (the emitting
side is the one rtrace shows for glow with maxrad 0: outward for cone and cylinder, inward for
cup, tube and bubble). Cylinders, which Radiance does take as sources, are also checked
against rtrace -ab 0. Every daylum figure comes with --direct-only, which still counts the
sensor's scattered ray that reaches the source (with its MIS weight), so counting a source
twice would show as an excess over the closed form.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.trace.tracehelp import daylum_lux, rtrace_lux, write_scene

L = 1000.0  # radiance of every source (W/sr/m^2 per channel); lux = 179 * L * ...
LUX = 179.0 * L


def _light(shape: str, mat: str = "light", extra: str = "") -> str:
    args = "3 1000 1000 1000" if mat != "glow" else f"4 1000 1000 1000 {extra or 0}"
    return f"void {mat} lm\n0\n0\n{args}\n\nlm {shape}\n"


def frustum_lux(pts, p0, p1, r0, r1, sign, visible=None, nv=500, nphi=2400, weight=None):
    """Quadrature of the irradiance (lux) from the lateral surface of a frustum at sensors
    pts (n, 6): midpoint rule over height fraction v and azimuth; dA = r(v) S dv dphi with S
    the slant length; front normal sign * (radial - k a) normalised. visible(x, y) -> bool
    (m,) adds an occlusion test (inward kinds seen through an opening); weight(x, y) -> (m,)
    multiplies the radiance (a spotlight's cone and focal rule)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    ax = p1 - p0
    h = np.linalg.norm(ax)
    a = ax / h
    t = np.cross(a, [1.0, 0, 0] if abs(a[0]) < 0.9 else [0, 1.0, 0])
    t /= np.linalg.norm(t)
    s = np.cross(a, t)
    k = (r1 - r0) / h
    slant = np.hypot(h, r1 - r0)
    v = (np.arange(nv) + 0.5) / nv
    phi = (np.arange(nphi) + 0.5) / nphi * 2 * np.pi
    V, PHI = np.meshgrid(v, phi, indexing="ij")
    V, PHI = V.ravel(), PHI.ravel()
    radial = np.cos(PHI)[:, None] * t + np.sin(PHI)[:, None] * s
    r = r0 + (r1 - r0) * V
    y = p0 + (V * h)[:, None] * a + r[:, None] * radial
    n = radial - k * a
    n = sign * n / np.linalg.norm(n, axis=1, keepdims=True)
    dA = r * slant / nv * (2 * np.pi / nphi)
    out = []
    for row in np.asarray(pts, float):
        x, nx = row[:3], row[3:] / np.linalg.norm(row[3:])
        w = y - x
        d2 = (w * w).sum(axis=1)
        d = np.sqrt(d2)
        cx = w @ nx / d
        cy = -(w * n).sum(axis=1) / d
        ok = (cx > 0) & (cy > 0)
        if visible is not None:
            ok &= visible(x, y)
        wt = 1.0 if weight is None else weight(x, y)
        out.append(LUX * np.sum(np.where(ok, wt * cx * cy / d2 * dA, 0.0)))
    return np.array(out)


def through_disc(z0: float, radius: float):
    """visible(x, y): the segment x -> y crosses the plane z = z0 inside the disc of radius
    ``radius`` around the z axis (light seen through a tube's or cup's bottom opening)."""
    def visible(x, y):
        f = (z0 - x[2]) / (y[:, 2] - x[2])
        c = x[None, :2] + f[:, None] * (y[:, :2] - x[None, :2])
        return (f > 0) & (f < 1) & ((c * c).sum(axis=1) < radius * radius)
    return visible


def _check(lux, err, exp, rel=0.01):
    exp = np.asarray(exp, float)
    assert np.all(np.abs(lux - exp) <= np.maximum(4 * err, rel * exp) + 1e-9), (lux, err, exp)


def test_cone_outward_on_and_off_axis(tmp_path):
    """Cone r0 0.1 at z 1 widening to r1 0.6 at z 2, emitting outward. On the axis below its
    apex, facing it: the surface fills the ring of directions between the two rims, so
    E = pi L (sin^2 b - sin^2 a), sin^2 = r^2 / (r^2 + h^2) of each rim. Off the axis: quadrature
    (the frustum is convex, so every front point is seen)."""
    p = write_scene(tmp_path, _light("cone c\n0\n0\n8 0 0 1  0 0 2  0.1 0.6\n"))
    pts = [[0, 0, 0, 0, 0, 1], [0.8, 0.3, 0.2, 0, 0, 1], [1.5, 0, 1.5, -1, 0, 0]]
    lux, err = daylum_lux(p, pts, samples=512, direct_only=True)
    exp = frustum_lux(pts, [0, 0, 1], [0, 0, 2], 0.1, 0.6, 1.0)
    closed = np.pi * LUX * (0.36 / (0.36 + 4) - 0.01 / (0.01 + 1))
    assert abs(exp[0] - closed) < 1e-3 * closed  # the quadrature itself
    _check(lux, err, exp)
    assert np.all(err < 0.01 * lux)


def test_cup_inside_and_through_its_opening(tmp_path):
    """Cup (inward cone) r0 0.6 at z 0 to r1 0.4 at z 1. On the axis inside at z0 facing up,
    every direction above the horizon meets the wall unless it leaves by the top rim:
    E = pi L h^2 / (h^2 + r1^2), h = 1 - z0; facing down: pi L z0^2 / (z0^2 + r0^2). Below the
    cup, off its axis: quadrature over the wall seen through the bottom opening."""
    p = write_scene(tmp_path, _light("cup c\n0\n0\n8 0 0 0  0 0 1  0.6 0.4\n"))
    pts = [[0, 0, 0.3, 0, 0, 1], [0, 0, 0.3, 0, 0, -1], [0.3, 0.2, -0.8, 0, 0, 1]]
    lux, err = daylum_lux(p, pts, samples=512, direct_only=True)
    exp = [np.pi * LUX * 0.49 / (0.49 + 0.16), np.pi * LUX * 0.09 / (0.09 + 0.36),
           frustum_lux(pts[2:], [0, 0, 0], [0, 0, 1], 0.6, 0.4, -1.0, through_disc(0, 0.6))[0]]
    _check(lux, err, exp)


def test_tube_inside_below_and_beside(tmp_path):
    """Tube radius 0.4 from z -1 to 1. On the axis at z0 facing +z: E = pi L h^2 / (h^2 + R^2),
    h = 1 - z0. On the axis below, facing up: the wall fills the directions between the two
    openings, E = pi L (R^2/(R^2 + d0^2) - R^2/(R^2 + d1^2)). Below, off the axis: quadrature
    through the bottom opening (the near wall hides part of the far wall)."""
    p = write_scene(tmp_path, _light("tube t\n0\n0\n7 0 0 -1  0 0 1  0.4\n"))
    pts = [[0, 0, 0.2, 0, 0, 1], [0, 0, -1.5, 0, 0, 1], [0.5, 0.1, -1.6, 0, 0, 1]]
    lux, err = daylum_lux(p, pts, samples=512, direct_only=True)
    R2 = 0.16
    exp = [np.pi * LUX * 0.64 / (0.64 + R2), np.pi * LUX * (R2 / (R2 + 0.25) - R2 / (R2 + 6.25)),
           frustum_lux(pts[2:], [0, 0, -1], [0, 0, 1], 0.4, 0.4, -1.0, through_disc(-1, 0.4))[0]]
    _check(lux, err, exp)


def test_glow_tube_within_and_beyond_maxrad(tmp_path):
    """Glow tube (radius 0.4, z -1 to 1) with maxrad 0.7, sensor on the axis at z 0.2 facing
    up: the wall within 0.7 m is sampled directly, the rest is counted only by scattered rays;
    the split must not change the answer E = pi L h^2 / (h^2 + R^2), h = 0.8. With maxrad 0 it
    is all scattered rays; with maxrad -1 it lights nothing."""
    exp = np.pi * LUX * 0.64 / 0.80
    for maxrad, want in (("0.7", exp), ("0", exp), ("-1", 0.0)):
        p = write_scene(tmp_path, _light("tube t\n0\n0\n7 0 0 -1  0 0 1  0.4\n", "glow", maxrad))
        lux, err = daylum_lux(p, [[0, 0, 0.2, 0, 0, 1]], samples=512, direct_only=True)
        _check(lux, err, [want])


def test_spotlight_cone_and_illum_cup(tmp_path):
    """A spotlight cone (outward, 60 degree beam along -z, focal distance 0.5 behind it) and
    an illum cup (void alternate): quadrature with the spotlight's beam test and Radiance's
    focal rule (radiance times (d / (d + f))^2, as rtrace does for polygon spotlights); the
    illum lights like a light of the same colour (counted once)."""
    cone = "cone c\n0\n0\n8 0 0 2  0 0 2.3  0.05 0.3\n"
    spot = "void spotlight lm 0 0 7 1000 1000 1000 60  0 0 -0.5\n\nlm " + cone
    p = write_scene(tmp_path, spot, "spot.rad")
    pts = [[0, 0, 0, 0, 0, 1], [0.6, 0.3, 0, 0, 0, 1], [2.0, 0, 0, 0, 0, 1]]
    lux, err = daylum_lux(p, pts, samples=512, direct_only=True)

    def beam(x, y):
        w = x - y
        d = np.linalg.norm(w, axis=1)
        inside = -w[:, 2] / d >= np.cos(np.radians(30))
        return np.where(inside, (d / (d + 0.5)) ** 2, 0.0)

    exp = frustum_lux(pts, [0, 0, 2], [0, 0, 2.3], 0.05, 0.3, 1.0, weight=beam)
    assert exp[2] == 0 and exp[0] > 0
    _check(lux, err, exp)
    cup = "cup u\n0\n0\n8 0 0 2  0 0 2.3  0.3 0.1\n"
    pi_ = write_scene(tmp_path, _light(cup, "illum"), "illum.rad")
    pl = write_scene(tmp_path, _light(cup), "light.rad")
    pts = [[0, 0, 0, 0, 0, 1], [0.2, 0.1, 2.1, 0, 0, 1], [0.1, 0, 2.2, 1, 0, 0]]
    li, ei = daylum_lux(pi_, pts, samples=512, bounces=3)
    ll, el = daylum_lux(pl, pts, samples=512, bounces=3)
    _check(li, ei, ll)
    exp = frustum_lux(pts[:1], [0, 0, 2], [0, 0, 2.3], 0.3, 0.1, -1.0, through_disc(2, 0.3))
    _check(li[:1], ei[:1], exp)


def test_long_tube_seen_from_beside_hides_its_inside(tmp_path):
    """A tube emits inward: from beside it (its outer side, black) only the wall seen through
    its two far openings lights the sensor. Each opening (radius 0.5, 10 m away) is bounded
    by its disc: E <= 2 L pi R^2 cos_disc cos_sensor / d^2 ~ 2.3e-3 L; without the tube
    hiding its own far wall the answer would be about pi L R / D ~ 1 L."""
    p = write_scene(tmp_path, _light("tube t\n0\n0\n7 0 0 -10  0 0 10  0.5\n"))
    lux, err = daylum_lux(p, [[1.5, 0, 0, -1, 0, 0]], samples=256, direct_only=True)
    d2 = 100 + 1.5**2
    bound = 2 * LUX * np.pi * 0.25 * (10 / np.sqrt(d2)) * (1.5 / np.sqrt(d2)) / d2
    assert 0 <= lux[0] <= 1.5 * bound


@pytest.mark.radiance
def test_cylinder_against_rtrace_and_quadrature(tmp_path, radiance):
    """Cylinder light (outward; Radiance takes it as a source): daylum against quadrature
    (1 %) and against rtrace -ab 0, whose cylinder source is an approximation (it came out
    0.3-3 % below the quadrature here, and -ds 0.005 -dj 1 does not close the gap): 5 %."""
    p = write_scene(tmp_path, _light("cylinder c\n0\n0\n7 -1 0 2  1 0 2  0.1\n"))
    pts = [[0, 0, 0, 0, 0, 1], [1.2, 0.5, 0.5, 0, 0, 1], [0, 1, 2, 0, -1, 0]]
    lux, err = daylum_lux(p, pts, samples=512, direct_only=True)
    exp = frustum_lux(pts, [-1, 0, 2], [1, 0, 2], 0.1, 0.1, 1.0)
    _check(lux, err, exp)
    ref = rtrace_lux(radiance, p, pts, "-ab", "0")
    assert np.allclose(lux, ref, rtol=0.05)


def test_bubble_inside_and_outside(tmp_path):
    """Bubble (inward sphere) radius 1: inside, every direction meets it, E = pi L for any
    position and orientation; outside, its black outer side hides it, E = 0."""
    p = write_scene(tmp_path, _light("bubble b\n0\n0\n4 0 0 0.3  1\n"))
    pts = [[0, 0, 0, 0, 0, 1], [0.5, 0.2, 0.4, 1, 0, 0], [0, 0, 2, 0, 0, -1]]
    lux, err = daylum_lux(p, pts, samples=128, direct_only=True)
    _check(lux, err, [np.pi * LUX, np.pi * LUX, 0.0], rel=0.005)


def test_spotlight_bubble_from_inside(tmp_path):
    """Spotlight bubble (radius 1, centre z 0.3), 90 degree beam along -z, focal distance
    0.4: the one bubble kind sampled directly (uniform directions from inside). Quadrature
    over directions w from the sensor: E = int L [-w . aim >= cos 45] (d / (d + f))^2 cos dw,
    d the distance to the bubble along w."""
    spot = "void spotlight lm 0 0 7 1000 1000 1000 90  0 0 -0.4\n\nlm bubble b 0 0 4 0 0 0.3 1\n"
    p = write_scene(tmp_path, spot)
    pts = [[0, 0, 0, 0, 0, 1], [0.3, 0.2, 0.1, 0.6, 0, 0.8], [0.2, 0, 0.5, 1, 0, 0]]
    lux, err = daylum_lux(p, pts, samples=512, direct_only=True)
    n = 1200
    ct = 1 - 2 * (np.arange(n) + 0.5) / n  # cos(theta) uniform: equal solid angles
    ph = (np.arange(2 * n) + 0.5) / (2 * n) * 2 * np.pi
    CT, PH = np.meshgrid(ct, ph, indexing="ij")
    st = np.sqrt(1 - CT**2)
    w = np.stack([st * np.cos(PH), st * np.sin(PH), CT], axis=-1).reshape(-1, 3)
    dw = 4 * np.pi / len(w)
    exp = []
    for row in pts:
        x, nx = np.array(row[:3]), np.array(row[3:])
        f = x - [0, 0, 0.3]
        b = w @ f
        d = -b + np.sqrt(b * b - (f @ f - 1))
        cos = w @ nx
        beam = w[:, 2] >= np.cos(np.radians(45))  # -w . aim with aim (0, 0, -1)
        exp.append(LUX * np.sum(np.where(beam & (cos > 0), (d / (d + 0.4)) ** 2 * cos, 0)) * dw)
    assert min(exp) > 0
    _check(lux, err, exp)


CLOSED_BOX_OBJ = """\
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 2 3 4
f 5 8 7 6
f 1 5 6 2
f 2 6 7 3
f 3 7 8 4
f 4 8 5 1
"""


def test_curved_mesh_light_hides_its_own_far_side(tmp_path):
    """A closed unit box from an .obj file, faces wound so their fronts face inward, as one
    mesh light: inside, E = pi L; outside, its black backs hide the inward-facing far faces,
    E = 0 (the mesh is one surface, so only its own self-shadow test can find this)."""
    (tmp_path / "box.obj").write_text(CLOSED_BOX_OBJ)
    p = write_scene(tmp_path, _light("mesh box\n1 box.obj\n0\n0\n"))
    pts = [[0.5, 0.5, 0.5, 0, 0, 1], [0.3, 0.6, 0.2, 0, 1, 0], [0.5, 0.5, 2.0, 0, 0, -1],
           [2.0, 0.5, 0.5, -1, 0, 0]]
    lux, err = daylum_lux(p, pts, samples=256, direct_only=True)
    _check(lux, err, [np.pi * LUX, np.pi * LUX, 0.0, 0.0])


LAMP_A = """
void light lp 0 0 3 50 50 50
lp polygon panel 0 0 12  -0.2 -0.2 0  -0.2 0.2 0  0.2 0.2 0  0.2 -0.2 0
void spotlight sp 0 0 7 400 400 400 50  0.3 0 -1.5
sp polygon spotface 0 0 12  0.45 -0.05 0  0.45 0.05 0  0.55 0.05 0  0.55 -0.05 0
void glow gl 0 0 4 200 200 200 1.5
gl sphere bulb 0 0 4 -0.5 0 -0.2 0.05
lp ring disc 0 0 8  0 0.5 0  0 0 -1  0 0.1
lp cylinder rod 0 0 7  0 -0.5 -0.1  0.3 -0.5 -0.1  0.03
"""
LAMP_B = """
void light lp 0 0 3 50 50 50
lp cone c 0 0 8  0 0 -0.1  0 0 -0.3  0.02 0.12
lp cup u 0 0 8  0.5 0 0  0.5 0 -0.2  0.05 0.1
lp tube t 0 0 7  -0.5 0 0  -0.5 0 -0.3  0.08
"""
PLACES = [["-rz", "30", "-s", "1.5", "-t", "1", "0", "2.5"], ["-ry", "20", "-t", "-1", "1", "2"]]


def _instanced_and_flat(tmp_path, radiance, lamp: str):
    """room_inst.rad (two instances of lamp.rad) and room_flat.rad (the same lamp written out
    by real xform with each instance's transform)."""
    (tmp_path / "lamp.rad").write_text(lamp)
    inst = "".join(f"void instance lamp{i}\n{1 + len(a)} lamp.rad {' '.join(a)}\n0\n0\n"
                   for i, a in enumerate(PLACES))
    flat = "".join(radiance("xform", *a, "lamp.rad", cwd=tmp_path) for a in PLACES)
    return write_scene(tmp_path, inst, "room_inst.rad"), write_scene(tmp_path, flat,
                                                                       "room_flat.rad")


SENSORS = [[x, y, 0, 0, 0, 1] for x in (-2.0, -0.5, 1.0, 2.5) for y in (-1.0, 0.5, 2.0)] + \
    [[0, 0, 1.2, 1, 0, 0], [0.3, 0.2, 1.0, -0.6, 0.8, 0], [0.35, -0.375, 0.2, 0, 0, 1]]


@pytest.mark.radiance
def test_lights_in_instances_equal_the_lamp_written_out_flat(tmp_path, radiance):
    """Polygon, spotlight (tilted axis, focal distance), glow (maxrad 1.5), ring and cylinder
    lights in two instances (rotated, one scaled by 1.5) light the floor exactly as the same
    lamp written out by xform (which turns the spotlight's axis and scales its focal distance
    and the glow's maxrad): daylum instance = daylum flat, and flat = rtrace -ab 0 within 3 %
    (rtrace itself ignores light sources inside instances: that octree gives 0). daylum
    samples a glow at any distance (maxrad is Radiance's shadow-test radius); rtrace -ab 0
    counts it within maxrad only, so its reference scene gives the glow a maxrad reaching
    every sensor."""
    pi, pf = _instanced_and_flat(tmp_path, radiance, LAMP_A)
    li, ei = daylum_lux(pi, SENSORS, samples=256, direct_only=True)
    lf, ef = daylum_lux(pf, SENSORS, samples=256, direct_only=True)
    assert np.all(np.abs(li - lf) <= 4 * np.hypot(ei, ef) + 1e-3 * lf), (li, lf)
    far = tmp_path / "far"
    far.mkdir()
    _, pr = _instanced_and_flat(far, radiance, LAMP_A.replace("200 200 200 1.5",
                                                              "200 200 200 100"))
    # rtrace's area sources subdivided finely (its default -ds 0.2 reads 2.5 % low at the
    # sensor facing the glow from 0.4 m)
    ref = rtrace_lux(radiance, pr, SENSORS, "-ab", "0", "-ds", "0.01")
    assert np.all(np.abs(lf - ref) <= 0.03 * ref + 4 * ef + 1e-6), (lf, ref)
    assert np.all(li > 0)


@pytest.mark.radiance
def test_cone_cup_tube_in_nested_instances_equal_the_flat_lamp(tmp_path, radiance):
    """Cone, cup and tube lights two instance levels deep (a pair of lamps, placed twice)
    equal the four lamps written out flat by xform with the composed transforms."""
    (tmp_path / "lamp.rad").write_text(LAMP_B)
    inner = [["-rz", "20"], ["-s", "0.8", "-t", "0.5", "0", "0"]]
    (tmp_path / "pair.rad").write_text("".join(
        f"void instance l{i}\n{1 + len(a)} lamp.rad {' '.join(a)}\n0\n0\n"
        for i, a in enumerate(inner)))
    pi = write_scene(tmp_path, "".join(
        f"void instance p{i}\n{1 + len(a)} pair.rad {' '.join(a)}\n0\n0\n"
        for i, a in enumerate(PLACES)), "room_inst.rad")
    pf = write_scene(tmp_path, "".join(radiance("xform", *a, *b, "lamp.rad", cwd=tmp_path)
                                       for b in PLACES for a in inner), "room_flat.rad")
    li, ei = daylum_lux(pi, SENSORS, samples=256, direct_only=True)
    lf, ef = daylum_lux(pf, SENSORS, samples=256, direct_only=True)
    assert np.all(np.abs(li - lf) <= 4 * np.hypot(ei, ef) + 1e-3 * lf), (li, lf)
    assert np.all(ei < 0.02 * li)


GREY_ROOM = """
void plastic grey 0 0 5 0.3 0.3 0.3 0 0
grey polygon floor 0 0 12  0 0 0  0 4 0  4 4 0  4 0 0
grey polygon ceiling 0 0 12  0 0 3  4 0 3  4 4 3  0 4 3
grey polygon w1 0 0 12  0 0 0  4 0 0  4 0 3  0 0 3
grey polygon w2 0 0 12  4 0 0  4 4 0  4 4 3  4 0 3
grey polygon w3 0 0 12  4 4 0  0 4 0  0 4 3  4 4 3
grey polygon w4 0 0 12  0 4 0  0 0 0  0 0 3  0 4 3
{mat}
lm cone shade 0 0 8  2 2 2.4  2 2 2.9  0.05 0.5
lm tube pipe 0 0 7  1 1 2.0  1 1 2.6  0.2
"""
ROOM_SENSORS = [[1, 3, 0.8, 0, 0, 1], [3, 1, 0.8, 0, 0, 1], [2, 2, 0.8, 0, 0, 1],
                [3.5, 3, 1.5, -1, 0, 0]]


def test_sampled_emitters_are_counted_once_in_a_grey_room(tmp_path):
    """Grey room (reflectance 0.3) lit by a cone (its outer side facing down) and a tube:
    the light sources sampled directly (next-event estimation + MIS share of scattered rays)
    against the same surfaces as glow with maxrad 0, which daylum never samples and counts
    only where a scattered ray reaches them (the independent estimator). Equal within the
    combined error; counting a sampled source twice would add its direct light (the
    --direct-only figure, at least a fifth of the total here) a second time."""
    light = "void light lm 0 0 3 100 100 100"
    glow = "void glow lm 0 0 4 100 100 100 0"
    pl = write_scene(tmp_path, GREY_ROOM.format(mat=light), "light.rad")
    pg = write_scene(tmp_path, GREY_ROOM.format(mat=glow), "glow.rad")
    ll, el = daylum_lux(pl, ROOM_SENSORS, samples=512, bounces=4, target_error=0)
    lg, eg = daylum_lux(pg, ROOM_SENSORS, samples=8192, bounces=4, target_error=0)
    dl, _ = daylum_lux(pl, ROOM_SENSORS, samples=512, direct_only=True, target_error=0)
    assert np.all(dl > 0.2 * ll)  # so that a double count stands out of the noise
    assert np.all(4 * np.hypot(el, eg) < 0.5 * dl)
    assert np.all(np.abs(ll - lg) <= 4 * np.hypot(el, eg)), (ll, el, lg, eg)


def test_direct_sampling_cuts_the_reported_error(tmp_path):
    """A small cone light 3 m above the sensors, 256 paths each: the error daylum reports with
    the cone sampled directly is under a fifth of the error of the same cone found only by
    scattered rays (glow maxrad 0, which is how a light cone was counted before)."""
    cone = "cone c 0 0 8  0.3 0.2 2.7  0.3 0.2 3.0  0.1 0.3\n"
    pl = write_scene(tmp_path, _light(cone), "light.rad")
    pg = write_scene(tmp_path, _light(cone, "glow", "0"), "glow.rad")
    pts = [[0, 0, 0, 0, 0, 1], [0.5, 0, 0, 0, 0, 1], [1, 1, 0, 0, 0, 1]]
    ll, el = daylum_lux(pl, pts, samples=256, direct_only=True, target_error=0)
    lg, eg = daylum_lux(pg, pts, samples=256, direct_only=True, target_error=0)
    assert np.all(el < 0.2 * eg) and np.all(el < 0.01 * ll), (el / ll, eg / lg)
    assert np.all(np.abs(ll - lg) <= 4 * np.hypot(el, eg))
