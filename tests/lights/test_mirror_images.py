"""Local light sources seen in planar mirrors: virtual sources (Radiance's mirror images).

Points in front of a mirror sample a light through it (its mirror image), so the reflected
light is part of the direct component (rtrace -ab 0) and counted once with interreflection.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.trace.tracehelp import daylum_lux, rtrace_lux, write_scene

BULB_OVER_MIRROR = """
void light bulb
0
0
3 1000 1000 1000
bulb sphere ball
0
0
4 0 0 1 0.05
void mirror mir
0
0
3 .8 .8 .8
{floor}
"""
FLOORS = {"polygon": "mir polygon floor\n0\n0\n12 -3 -3 0  3 -3 0  3 3 0  -3 3 0",
          "ring": "mir ring floor\n0\n0\n8 0 0 0  0 0 1  0 3"}


def bulb_image_lux(rho=0.8):
    """Sensors (3, 6) under BULB_OVER_MIRROR and the closed form of their lux from the bulb's
    image at (0, 0, -1) in a mirror of reflectance rho: E = rho L pi (r/d)^2 cos."""
    pts = np.array([[0.3, 0, 0.5, 0, 0, -1], [1, 0.5, 0.3, 0, 0, -1],
                    [-0.5, 0.2, 0.6, -0.6, 0, -0.8]])
    L, r = 1000 * 179, 0.05
    d = np.array([0, 0, -1.0]) - pts[:, :3]
    dist = np.linalg.norm(d, axis=1)
    n = pts[:, 3:] / np.linalg.norm(pts[:, 3:], axis=1)[:, None]
    return pts, rho * L * np.pi * (r / dist) ** 2 * np.einsum("ij,ij->i", d, n) / dist


@pytest.mark.radiance
@pytest.mark.parametrize("shape", ["polygon", "ring"])
def test_sphere_light_seen_in_a_mirror_floor(tmp_path, radiance, shape):
    """A sphere light (radiance L, radius r) 1 m above a 0.8 mirror: a downward sensor sees
    only its image at (0, 0, -1): E = 0.8 L pi (r/d)^2 cos, d the distance to the image;
    rtrace -ab 0 agrees, and paths that reach the bulb by the mirror add nothing more."""
    p = write_scene(tmp_path, BULB_OVER_MIRROR.format(floor=FLOORS[shape]))
    pts, exact = bulb_image_lux()
    lux, _ = daylum_lux(p, pts, samples=256, direct_only=True)
    assert np.allclose(lux, exact, rtol=2e-3)
    ref = rtrace_lux(radiance, p, pts, "-ab", "0")
    assert np.allclose(ref, exact, rtol=2e-3)
    lux_b, err_b = daylum_lux(p, pts, samples=256, bounces=3)
    assert np.all(np.abs(lux_b - exact) < 4 * err_b + 2e-3 * exact)


MIRROR_ROOM = """
void light bulb
0
0
3 500 500 500
bulb sphere ball
0
0
4 1.5 2 2.2 0.08
void plastic grey
0
0
5 .5 .5 .5 0 0
void mirror mir
0
0
3 .85 .85 .85
grey polygon floor
0
0
12 0 0 0  0 4 0  4 4 0  4 0 0
grey polygon ceiling
0
0
12 0 0 3  4 0 3  4 4 3  0 4 3
grey polygon wall_y0
0
0
12 0 0 0  4 0 0  4 0 3  0 0 3
grey polygon wall_y4
0
0
12 0 4 0  0 4 3  4 4 3  4 4 0
grey polygon wall_x0
0
0
12 0 0 0  0 0 3  0 4 3  0 4 0
mir polygon wall_x4
0
0
12 4 0 0  4 0 3  4 4 3  4 4 0
"""


@pytest.mark.radiance
def test_mirror_wall_in_a_lit_room_counted_once(tmp_path, radiance):
    """A grey room with one mirror wall and a sphere light: the direct part (light and its
    image) agrees with rtrace -ab 0 and one bounce with rtrace -ab 1; counting the light
    seen in the mirror twice (by its virtual source and by scattered rays) would be
    +20-60 % at these sensors."""
    p = write_scene(tmp_path, MIRROR_ROOM)
    pts = [[1, 1, 0.8, 0, 0, 1], [3, 3, 0.8, 0, 0, 1], [3.5, 2, 1.5, 1, 0, 0],
           [2, 0.5, 1.2, 0, 1, 0]]
    lux, _ = daylum_lux(p, pts, samples=256, direct_only=True)
    ref0 = rtrace_lux(radiance, p, pts, "-ab", "0")
    assert np.allclose(lux, ref0, rtol=3e-3)
    lux, err = daylum_lux(p, pts, samples=2048, bounces=1)
    ref = rtrace_lux(radiance, p, pts, "-ab", "1", "-ad", "8192", "-aa", "0", "-lw", "1e-6")
    assert np.all(np.abs(lux - ref) <= 3 * err + 0.02 * ref)
