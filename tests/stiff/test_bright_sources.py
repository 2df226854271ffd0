"""A tiny very bright source beside a dim large one: both must be counted, neither swamped.

Sun-like: a 0.5 deg source of 1e7 W/sr/m^2 with a uniform sky of 10 W/sr/m^2 (ratio 1e6 in
radiance); closed forms E = L_sun pi sin^2(delta) cos(alpha) + pi L_sky (1 + cos b)/2.
Local: a 1 mm sphere of 1e8 beside a 1 m^2 panel of 10; E = pi L r^2 cos/d^2 + L * factor.
"""

from __future__ import annotations

import math

import numpy as np

from tests.support.closed_forms import LUX, polygon_factor, sphere_factor


def _irr(text, S, **kw):
    import daylum.drivers
    import daylum.scene
    S = np.array(S, float)
    S[:, 3:] /= np.linalg.norm(S[:, 3:], axis=1, keepdims=True)  # the API takes unit normals
    return daylum.drivers.irradiance(daylum.scene.load_text(text), S, **kw)  # default settings


def test_sun_and_dim_sky():
    alt = math.radians(35)
    d = np.array([math.cos(alt), 0.0, math.sin(alt)])
    delta = math.radians(0.25)
    text = ("void light solar 0 0 3 1e7 1e7 1e7\n"
            f"solar source sun 0 0 4 {d[0]:.15g} 0 {d[2]:.15g} 0.5\n"
            "void glow skyg 0 0 4 10 10 10 0\nskyg source sky 0 0 4 0 0 1 180\n")
    S = np.array([[0, 0, 0, 0, 0, 1], [0, 0, 0, *d], [0, 0, 0, -1, 0, 0],
                  [0, 0, 0, math.sin(math.radians(30)), 0, math.cos(math.radians(30))]])
    res = _irr(text, S)
    exact = []
    for s in S:
        n = s[3:]
        ca = n @ d
        sun = 1e7 * math.pi * math.sin(delta) ** 2 * ca if ca > math.sin(delta) else 0.0
        exact.append(LUX * (sun + math.pi * 10 * (1 + n[2]) / 2))
    exact = np.array(exact)
    assert np.all(np.isfinite(res.lux))
    np.testing.assert_allclose(res.lux, exact, rtol=0.01)
    # the sky alone matters for the sensor facing away from the sun: not drowned by the sun
    assert abs(res.lux[2] / exact[2] - 1) < 0.01


def test_tiny_bright_sphere_beside_dim_panel():
    text = ("void light hot 0 0 3 1e8 1e8 1e8\nhot sphere dot 0 0 4 0.5 0 2 0.001\n"
            "void light dim 0 0 3 10 10 10\n"
            "dim polygon panel 0 0 12 -1 -0.5 2.5 -1 0.5 2.5 0 0.5 2.5 0 -0.5 2.5\n")
    panel = [(-1, -0.5, 2.5), (-1, 0.5, 2.5), (0, 0.5, 2.5), (0, -0.5, 2.5)]
    S = np.array([[0, 0, 0, 0, 0, 1], [-0.5, 0, 1, 0, 0, 1], [1, 0, 0.5, -0.5, 0, 1]], float)
    res = _irr(text, S)
    S[:, 3:] /= np.linalg.norm(S[:, 3:], axis=1, keepdims=True)
    exact = np.array([LUX * (1e8 * sphere_factor(s[:3], s[3:], (0.5, 0, 2), 0.001)
                             + 10 * polygon_factor(s[:3], s[3:], panel)) for s in S])
    np.testing.assert_allclose(res.lux, exact, rtol=0.01)
