"""One test per light-source rule of the scene language (DESIGN.md section 2).

Each states its closed form, or compares with real rtrace -I on the same scene.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.trace.tracehelp import daylum_lux, rtrace_lux, write_scene

LIGHT_SPHERE = """
void light bulb
0
0
3 1000 1000 1000
bulb sphere ball
0
0
4 0 0 2 0.05
"""


def test_light_sphere_inverse_square_and_cosine(tmp_path):
    """Lambertian sphere radius r, radiance L: E = pi L (r/d)^2 cos(theta) (exact)."""
    p = write_scene(tmp_path, LIGHT_SPHERE)
    pts = [[0, 0, 0, 0, 0, 1], [0, 0, 1, 0, 0, 1], [1, 0, 2, -1, 0, 0],
           [0, 0, 0, np.sin(0.5), 0, np.cos(0.5)], [0, 0, 0, 0, 0, -1]]
    lux, err = daylum_lux(p, pts, samples=256)
    L = 1000 * 179
    exp = np.array([np.pi * L * (0.05 / 2) ** 2, np.pi * L * 0.05**2, np.pi * L * 0.05**2,
                    np.pi * L * (0.05 / 2) ** 2 * np.cos(0.5), 0.0])
    assert np.allclose(lux, exp, rtol=0.01, atol=1e-9)


def test_light_not_counted_twice_with_interreflection(tmp_path):
    """Free space, one light: bounces add nothing, so E with 5 bounces equals E direct."""
    p = write_scene(tmp_path, LIGHT_SPHERE)
    pts = [[0.3, 0, 0, 0, 0, 1], [0, 0.5, 1.5, 0, 0, 1]]
    direct, _ = daylum_lux(p, pts, samples=256, direct_only=True)
    full, err = daylum_lux(p, pts, samples=256, bounces=5)
    assert np.allclose(full, direct, rtol=0.005)


def test_ring_source_on_axis(tmp_path):
    """Disc of radius a, radiance L, at height h on axis: E = pi L a^2 / (a^2 + h^2)."""
    p = write_scene(tmp_path, """
void light disc_mat
0
0
3 10 10 10
disc_mat ring disc
0
0
8 0 0 1.5  0 0 -1  0 0.6
""")
    lux, err = daylum_lux(p, [[0, 0, 0, 0, 0, 1]], samples=2048)
    exp = np.pi * 10 * 179 * 0.36 / (0.36 + 2.25)
    assert abs(lux[0] - exp) < max(4 * err[0], 0.01 * exp)


SPOT = """
void spotlight sp
0
0
7 100 100 100 60 0 0 -2
sp polygon lamp
0
0
12 -0.1 -0.1 3  -0.1 0.1 3  0.1 0.1 3  0.1 -0.1 3
"""


@pytest.mark.radiance
def test_spotlight_cone_and_focal_distance(tmp_path, radiance):
    """Spotlight: no light outside its cone (60 deg full angle); the direction vector's length
    (2) is the focal distance behind the surface, so E ~ L A cos / (d + 2)^2 (rtrace -ab 0)."""
    p = write_scene(tmp_path, SPOT)
    pts = [[0, 0, 0, 0, 0, 1], [1, 0, 0, 0, 0, 1], [2, 0, 0, 0, 0, 1], [0, 0, 1, 0, 0, 1]]
    lux, err = daylum_lux(p, pts, samples=4096)
    ref = rtrace_lux(radiance, p, pts, "-ab", "0", "-dj", "1", "-ds", "0.01")
    assert lux[2] == 0 and ref[2] == 0          # (2, 0, 0) is outside the 30 deg half cone
    # the point-source limit with the focal rule: L A / (3 + 2)^2
    assert abs(lux[0] - 100 * 0.04 / 25 * 179) < 0.02 * lux[0]
    assert np.allclose(lux, ref, rtol=0.03, atol=0.01)


def test_glow_zero_lights_through_interreflection(tmp_path):
    """glow maxrad = 0 is never shadow-tested but still lights: the uniform glow hemisphere
    gives E = pi L (closed form), also with direct_only since it is seen directly."""
    p = write_scene(tmp_path, """
void glow g
0
0
4 2 2 2 0
g source up
0
0
4 0 0 1 180
""")
    lux, err = daylum_lux(p, [[0, 0, 0, 0, 0, 1]], samples=64)
    assert abs(lux[0] - np.pi * 2 * 179) < 1e-6 * lux[0]


GLOW_BALL = """
void glow g
0
0
4 50 50 50 {maxrad}
g sphere ball
0
0
4 0 0 2 0.1
"""


@pytest.mark.parametrize("maxrad", [0.0, 1.0, 5.0])
def test_glow_lights_within_and_beyond_maxrad(tmp_path, maxrad):
    """A glow sphere with maxrad > 0 is sampled at any distance, one with maxrad 0 is found by
    scattered rays only; either way E = pi L (r/d)^2 (no double counting)."""
    p = write_scene(tmp_path, GLOW_BALL.format(maxrad=maxrad))
    pts = [[0, 0, 1.5, 0, 0, 1], [0, 0, 0, 0, 0, 1]]
    lux, err = daylum_lux(p, pts, samples=4096)
    exp = np.pi * 50 * 179 * (0.1 / np.array([0.5, 2.0])) ** 2
    assert np.all(np.abs(lux - exp) < np.maximum(4 * err, 0.01 * exp))


def test_glow_negative_maxrad_lights_nothing_but_is_seen(tmp_path):
    """glow maxrad < 0 contributes no illumination (E = 0) yet a camera ray sees L."""
    import daylum.drivers
    import daylum.scene
    p = write_scene(tmp_path, GLOW_BALL.format(maxrad=-1))
    lux, _ = daylum_lux(p, [[0, 0, 0, 0, 0, 1]], samples=256)
    assert lux[0] == 0
    res = daylum.drivers.radiance(daylum.scene.load(p), [[0, 0, 0]], [[0, 0, 1]], samples=4)
    assert np.allclose(res.rgb, 50)


ILLUM_ROOM = """
void glow skyglow
0
0
4 3 3 3 0
skyglow source sky
0
0
4 0 0 1 180
void plastic white
0
0
5 .6 .6 .6 0 0
void illum window_illum
1 void
0
3 2 2 2
white polygon floor
0
0
12 0 0 0  4 0 0  4 4 0  0 4 0
white polygon wall1
0
0
12 0 0 0  0 0 3  4 0 3  4 0 0
white polygon wall2
0
0
12 4 0 0  4 0 3  4 4 3  4 4 0
white polygon wall3
0
0
12 4 4 0  4 4 3  0 4 3  0 4 0
white polygon wall4
0
0
12 0 4 0  0 4 3  0 0 3  0 0 0
white polygon ceil1
0
0
12 0 0 3  0 4 3  1.5 4 3  1.5 0 3
white polygon ceil2
0
0
12 2.5 0 3  2.5 4 3  4 4 3  4 0 3
white polygon ceil3
0
0
12 1.5 0 3  1.5 1.5 3  2.5 1.5 3  2.5 0 3
white polygon ceil4
0
0
12 1.5 2.5 3  1.5 4 3  2.5 4 3  2.5 2.5 3
window_illum polygon skylight
0
0
12  1.5 1.5 3   1.5 2.5 3   2.5 2.5 3   2.5 1.5 3
{extra}
"""


@pytest.mark.radiance
def test_illum_is_a_source_and_counted_once(tmp_path, radiance):
    """illum: a source for shadow rays (its radiance 2), never counted again by scattered
    rays, and the sky (glow 3) behind it never lights the room: agrees with rtrace -ab 3."""
    p = write_scene(tmp_path, ILLUM_ROOM.format(extra=""))
    pts = [[2, 2, 0.8, 0, 0, 1], [0.5, 0.5, 0.8, 0, 0, 1], [2, 2, 2.5, 1, 0, 0]]
    lux, err = daylum_lux(p, pts, samples=2048, bounces=3)
    ref = rtrace_lux(radiance, p, pts, "-ab", "3", "-ad", "4096", "-aa", "0", "-lw", "1e-5")
    assert np.allclose(lux, ref, rtol=0.04)


@pytest.mark.radiance
def test_illum_alternate_material_seen_by_other_rays(tmp_path):
    """A camera ray through a void illum sees what is behind it (the glow sky, L = 3)."""
    import daylum.drivers
    import daylum.scene
    p = write_scene(tmp_path, ILLUM_ROOM.format(extra=""))
    res = daylum.drivers.radiance(daylum.scene.load(p), [[2, 2, 1]], [[0, 0, 1]], samples=4)
    assert np.allclose(res.rgb, 3)


@pytest.mark.radiance
def test_glow_never_lights_the_far_side_of_an_illum(tmp_path, radiance):
    """A glow (maxrad 10) just outside the illum window adds nothing inside the room: the
    illum alone lights it (same answer as without the glow, and as rtrace)."""
    extra = """
void glow lamp
0
0
4 500 500 500 10
lamp sphere lampball
0
0
4 2 2 3.3 0.1
"""
    p0 = write_scene(tmp_path, ILLUM_ROOM.format(extra=""), "a.rad")
    p1 = write_scene(tmp_path, ILLUM_ROOM.format(extra=extra), "b.rad")
    pts = [[2, 2, 0.8, 0, 0, 1], [1, 1, 0.8, 0, 0, 1]]
    l0, e0 = daylum_lux(p0, pts, samples=1024, bounces=2)
    l1, e1 = daylum_lux(p1, pts, samples=1024, bounces=2)
    assert np.all(np.abs(l1 - l0) < 4 * np.hypot(e0, e1) + 1e-9)
    ref = rtrace_lux(radiance, p1, pts, "-ab", "2", "-ad", "4096", "-aa", "0", "-lw", "1e-5")
    assert np.allclose(l1, ref, rtol=0.04)


def test_distant_sun_cosine_law(tmp_path):
    """A distant light source of solid angle w, radiance L: E = L w cos(theta)."""
    p = write_scene(tmp_path, """
void light sunlight
0
0
3 1e5 1e5 1e5
sunlight source sun
0
0
4 0 -1 1 0.533
""")
    w = 2 * np.pi * (1 - np.cos(np.radians(0.533) / 2))
    pts = [[0, 0, 0, 0, 0, 1], [0, 0, 0, 0, -1, 0], [0, 0, 0, 0, 1, 0]]
    lux, _ = daylum_lux(p, pts, samples=64)
    exp = 1e5 * 179 * w * np.array([np.sqrt(0.5), np.sqrt(0.5), 0])
    assert np.allclose(lux, exp, rtol=0.002, atol=1e-9)


@pytest.mark.radiance
def test_light_shelf_mirror_carries_the_sun(tmp_path, radiance):
    """A mirror shelf under an opaque roof: the ceiling above it is lit by the reflected sun
    (Radiance's virtual source); agrees with rtrace -ab 3."""
    p = write_scene(tmp_path, """
void light sunlight
0
0
3 5e4 5e4 5e4
sunlight source sun
0
0
4 0 -1 1 0.533
void plastic grey
0
0
5 .5 .5 .5 0 0
void mirror shelf_mirror
0
0
3 .9 .9 .9
grey polygon floor
0
0
12 -2 -2 0  2 -2 0  2 2 0  -2 2 0
grey polygon roof
0
0
12 -2 -2 3  -2 2 3  2 2 3  2 -2 3
shelf_mirror polygon shelf
0
0
12 -2 -2 1.5  2 -2 1.5  2 2 1.5  -2 2 1.5
""")
    pts = [[0, 0, 2.9, 0, 0, 1], [1, 1, 2.9, 0, 0, 1], [0, -1.2, 2.0, 0, 0, -1]]
    lux, err = daylum_lux(p, pts, samples=1024, bounces=2)
    ref = rtrace_lux(radiance, p, pts, "-ab", "2", "-ad", "4096", "-aa", "0", "-lw", "1e-6")
    assert np.allclose(lux, ref, rtol=0.04)
