"""Sensors on a surface, at its edge, a hair behind it, and grazing a wall.

Scene: a sphere light (r 0.05 m, radiance 1000) at (1, 0, 2) above a 10 x 10 m floor
(plastic 0.5) and beside a wall in the plane x = 0. A floor sensor sees no floor light, so
E = pi L (r/d)^2 cos exactly (plus the wall's reflection where it sees the wall).
rtrace gives the same on the surface and at the edge; a hair (1e-6 m) behind the floor it
still sees the light (its ray origins skip 1e-6 m); daylum's offset scales with the scene
(docs/stability.md), so 1 mm behind is in the shadow for both.
"""

from __future__ import annotations

import numpy as np

from tests.support.closed_forms import LUX, sphere_factor

SCENE = ("void light l 0 0 3 1000 1000 1000\nl sphere s 0 0 4 1 0 2 0.05\n"
         "void plastic f 0 0 5 .5 .5 .5 0 0\n"
         "f polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n")
WALL = "f polygon wall 0 0 12 0 -5 0 0 5 0 0 5 5 0 -5 5\n"


def _irr(text, S, **kw):
    import daylum.drivers
    import daylum.scene
    return daylum.drivers.irradiance(daylum.scene.load_text(text), np.asarray(S, float),
                                   samples=256, target_error=0, **kw)


def test_on_the_surface_at_its_edge_and_behind_it():
    S = [[0.3, 0.2, 0, 0, 0, 1], [5, 0, 0, 0, 0, 1], [-5, -5, 0, 0, 0, 1],
         [0.3, 0.2, -1e-6, 0, 0, 1], [0.3, 0.2, -1e-3, 0, 0, 1]]
    res = _irr(SCENE, S)
    exact = [LUX * 1000 * sphere_factor(s[:3], s[3:], (1, 0, 2), 0.05) for s in S[:3]]
    np.testing.assert_allclose(res.lux[:3], exact, rtol=1e-3)
    assert np.isfinite(res.lux[3]) and 0 <= res.lux[3] <= exact[0] * 1.001  # a hair: either
    assert res.lux[4] == 0  # 1 mm behind the floor: in its shadow


def test_grazing_sensor_with_normal_parallel_to_a_wall():
    """Sensors in the wall plane facing up see the light (wholly at x > 0) in full and the
    wall edge-on (nothing); a hair (1e-9 m) or 0.1 mm in front they also see the lit wall's
    reflection over half their hemisphere: the two must agree (no jump, no NaN)."""
    S = [[0, 1, 1, 0, 0, 1], [1e-9, 1, 1, 0, 0, 1], [1e-4, 1, 1, 0, 0, 1]]
    res = _irr(SCENE + WALL, S)
    direct = LUX * 1000 * sphere_factor(S[0][:3], S[0][3:], (1, 0, 2), 0.05)
    assert np.all(np.isfinite(res.lux))
    assert abs(res.lux[0] / direct - 1) < 0.002
    assert np.all(res.lux[1:] > direct)
    assert abs(res.lux[1] - res.lux[2]) <= 4 * np.hypot(*res.lux_stderr[1:]) + 0.01 * res.lux[2]


def test_sensor_facing_into_a_wall_it_touches():
    """A sensor on the wall facing into it sees only the wall's back: no light, no NaN."""
    res = _irr(SCENE + WALL, [[0, 1, 1, -1, 0, 0], [1e-9, 1, 1, -1, 0, 0]])
    assert np.all(np.isfinite(res.lux)) and np.all(res.lux >= 0)
    assert np.all(res.lux < 1.0)
