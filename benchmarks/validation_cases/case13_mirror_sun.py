"""13_mirror_sun: a horizontal mirror (light shelf) reflecting the sun onto the sensors."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

import math

import numpy as np

from tests.support.closed_forms import cap_factor, unit

from .common import poly, sensor

ALT = math.radians(50)
ANG, LS, RHO = 0.533, 4.0e6, 0.9  # sun diameter (deg), its radiance, mirror reflectance
D = np.array([math.cos(ALT), 0.0, math.sin(ALT)])
DV = np.array([D[0], 0, -D[2]])  # direction to the virtual (mirrored) sun from above


def _expected(p, n, mirror_hit):
    """(irradiance W/m^2, basis) of a sensor whose view of the sun's image is mirror_hit."""
    delta = math.radians(ANG / 2)
    if mirror_hit:
        t = p[2] / D[2]
        xh, yh = p[0] + t * D[0], p[1]
        assert abs(xh) < 0.95 and abs(yh) < 0.95
        a = math.acos(np.clip(n @ DV, -1, 1))
        e = RHO * LS * cap_factor(delta, a)
        basis = "rho_mirror * pi sin^2(delta) cos(alpha) L (sun image in the mirror)"
        if n @ D > 0:
            e += LS * cap_factor(delta, math.acos(n @ D))
            basis += " + direct sun"
        return e, basis
    e = LS * cap_factor(delta, math.acos(n @ D))
    return e, "direct sun only (mirror is behind the sensor plane)"


def _sensors():
    sens = []
    for lab, p, n, mirror_hit in (
        ("down_sees_sun_image", (-1.0, 0.3, 0.8), (0, 0, -1), True),
        ("aimed_at_image", (-0.5, -0.2, 0.6), -DV * -1, True),
        ("tilted_down_x", (-0.8, 0, 1.0), (0.5, 0, -1), True),
        ("up_direct_only", (0.2, 0.2, 0.5), (0, 0, 1), False),
        ("down_image_misses", (0.5, 0, 1.0), (0, 0, -1), None),
    ):
        n = unit(n)
        p = np.asarray(p, float)
        if mirror_hit is None:
            t = p[2] / D[2]
            assert p[0] + t * D[0] > 1 + 0.05
            sens.append(sensor(lab, p, n, 0.0, "reflection point beyond the mirror; sun behind"))
            continue
        e, basis = _expected(p, n, mirror_hit)
        sens.append(sensor(lab, p, n, 179 * e, basis))
    return sens


def make():
    scene = (
        "void light solar\n0\n0\n3 %g %g %g\n\n" % (LS, LS, LS)
        + "solar source sun\n0\n0\n4 %.12g 0 %.12g %g\n\n" % (D[0], D[2], ANG)
        + "void mirror shelf_mirror\n0\n0\n3 %g %g %g\n\n" % (RHO, RHO, RHO)
        + poly("shelf_mirror", "shelf", [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)])
    )
    return dict(
        name="13_mirror_sun",
        title="Mirror (light shelf) reflecting the sun onto the receivers",
        description="Horizontal 2 x 2 m mirror (reflectance 0.9) at z=0 facing up; sun (0.533 deg, "
        "4e6 W/sr/m2) at altitude 50 deg towards +x. Sensors above the mirror facing down see the "
        "sun's image; one sees only the direct sun; one's image point lies beyond the mirror.",
        expected_source="E = rho L pi sin^2(delta) cos(alpha) for the mirrored sun direction "
        "(x, 0, -z) plus the direct sun where the sun is in front.",
        tolerance="2% relative (0.05 lux absolute for the zero sensor)",
        features=["mirror", "light", "source", "distant", "virtual_source"],
        scene=scene,
        sensors=_sensors(),
        rtrace_opts="-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -dr 2 -lr 0 -lw 1e-6",
        repeat=1,
    )
