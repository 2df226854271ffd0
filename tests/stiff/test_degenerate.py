"""Coincident and near-coincident surfaces, zero-area and sliver polygons, non-planar ones.

Scene: a sphere light (r 0.05, radiance 1000) at (0, 0, 2) over a floor. Direct light on the
floor is pi L (r/d)^2 cos whatever the floor is made of; degenerate extra polygons must not
block it, and no figure may be NaN or negative. Expected rtrace behaviour (run for
docs/stability.md): oconv warns "zero area" and drops the polygon; rtrace warns
"non-planar vertex" and still uses it; of two coincident polygons it shows one.
"""

from __future__ import annotations

import numpy as np

from tests.support.closed_forms import LUX, sphere_factor

LIGHT = "void light l 0 0 3 1000 1000 1000\nl sphere s 0 0 4 0 0 2 0.05\n"
FLOOR = ("void plastic f 0 0 5 .5 .5 .5 0 0\n"
         "f polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n")
RED = "void plastic red 0 0 5 .9 .1 .1 0 0\n"
DIRECT = LUX * 1000 * sphere_factor((0, 0, 0), (0, 0, 1), (0, 0, 2), 0.05)


def _irr(text, S):
    import daylum.drivers
    import daylum.scene
    return daylum.drivers.irradiance(daylum.scene.load_text(text), np.asarray(S, float),
                                   samples=256, target_error=0)


def _floor_seen_from_above(rho_lux_weight):
    """Irradiance (lux) at (0, 0, 1) facing down from a Lambertian floor of reflectance
    weight rho lit by the sphere: quadrature of rho E(x)/pi cos cos/r^2 over the floor."""
    x = np.linspace(-5, 5, 801)
    X, Y = np.meshgrid(x, x)
    d2 = X**2 + Y**2 + 4
    E = np.pi * 1000 * 0.05**2 * 2 / d2**1.5  # pi L r^2 cos/d^2 from (0,0,2)
    r2 = X**2 + Y**2 + 1
    k = 1 / r2**2  # cos_s cos_f / r^2 with both cosines 1/sqrt(r2)
    dA = (x[1] - x[0]) ** 2
    return LUX * rho_lux_weight * float(np.sum(E / np.pi * k) * dA)


def test_coincident_and_near_coincident_floors():
    """Two floors in one plane (grey 0.5 and red): either may be seen, never a mix that gains
    energy; 1e-7 m apart: the upper one (red) is seen, as in rtrace."""
    S = [[0, 0, 0, 0, 0, 1], [0, 0, 1, 0, 0, -1]]
    grey = _floor_seen_from_above(0.5)
    red = _floor_seen_from_above(0.265 * 0.9 + 0.670 * 0.1 + 0.065 * 0.1)
    same = _irr(LIGHT + FLOOR + RED + FLOOR.replace("f polygon floor", "red polygon f2")
                .split("\n", 1)[1], S)
    assert abs(same.lux[0] / DIRECT - 1) < 1e-3
    assert red * 0.97 <= same.lux[1] <= grey * 1.03
    near = _irr(LIGHT + FLOOR + RED
                + "red polygon f2 0 0 12 -5 -5 1e-7 5 -5 1e-7 5 5 1e-7 -5 5 1e-7\n", S)
    assert abs(near.lux[0] / DIRECT - 1) < 1e-3
    assert abs(near.lux[1] / red - 1) < 0.03


def test_zero_area_sliver_and_non_planar_polygons():
    """Zero-area (collinear) and sliver (1e-9 m wide) polygons between light and sensor do
    not block it; a non-planar floor (one corner 0.3 m up) still reflects, finitely."""
    import daylum.geometry
    import daylum.scene

    zero = "f polygon z 0 0 9 -1 0 1 0 0 1 1 0 1\n"
    sliver = "f polygon sl 0 0 12 -5 0 1 5 0 1 5 1e-9 1 -5 1e-9 1\n"
    warped = "f polygon w 0 0 12 -5 -5 -1 5 -5 -1 5 5 -0.7 -5 5 -1\n"
    text = LIGHT + FLOOR.split("f polygon")[0] + zero + sliver + warped
    res = _irr(text, [[0, 0, 0, 0, 0, 1], [0, 0, 0.5, 0, 0, -1]])
    assert abs(res.lux[0] / DIRECT - 1) < 1e-3
    assert np.all(np.isfinite(res.lux)) and res.lux[1] > 0
    geom = daylum.geometry.build(daylum.scene.load_text(text))
    assert any("area" in str(w) or "degenerate" in str(w) for w in geom.warnings)
