"""14_spotlight: a 60 deg spotlight, inverse square inside its cone, dark outside."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

import math

import numpy as np

from tests.support.closed_forms import unit

from .common import sensor

L, R, Z = 2.0e5, 0.01, 3.0  # radiance, bulb radius, height
FOCAL = 1.0  # length of the direction vector: focus 1 m behind the centre (as usually written)


def _sensors():
    sens = []
    for lab, ang_deg, n in (
        ("axis_up", 0, (0, 0, 1)),
        ("15deg_up", 15, (0, 0, 1)),
        ("25deg_up", 25, (0, 0, 1)),
        ("20deg_facing", 20, None),
        ("40deg_outside_zero", 40, (0, 0, 1)),
        ("55deg_outside_zero", 55, None),
    ):
        a = math.radians(ang_deg)
        p = np.array([Z * math.tan(a), 0, 0.0])
        dv = np.array([0, 0, Z]) - p
        dist = np.linalg.norm(dv)
        nn = unit(dv) if n is None else unit(n)
        if ang_deg < 30:
            e = math.pi * L * R**2 / (dist + FOCAL) ** 2 * (nn @ unit(dv))
            basis = "pi L r^2 cos/(d+f)^2 inside the 60 deg cone (f = 1 m focal distance)"
        else:
            e, basis = 0.0, "outside the spotlight cone"
        sens.append(sensor(lab, p, nn, 179 * e, basis))
    return sens


def make():
    scene = ("void spotlight spot\n0\n0\n7 %g %g %g 60 0 0 -1\n\n" % (L, L, L)
             + "spot sphere bulb\n0\n0\n4 0 0 %g %g\n" % (Z, R))
    return dict(
        name="14_spotlight",
        title="Spotlight: inverse square inside its 60 deg cone, dark outside",
        description="Spotlight sphere r=0.01 m, radiance 2e5, cone 60 deg pointing down, direction "
        "vector (0 0 -1) (its length, 1 m, is the focal distance behind the centre), at z=3; free "
        "space. Sensors on the floor at 0, 15, 25 deg off the axis (inside), "
        "40 and 55 deg (outside).",
        expected_source="Inside the cone: E = pi L r^2 cos/(d+f)^2 with f = |direction| = 1 m "
        "(Radiance's spotlight definition: intensity falls off from the focus behind the source; "
        "a sphere source otherwise gives pi L r^2 cos/d^2); outside: 0.",
        tolerance="2% relative (0.05 lux absolute for the zero sensors)",
        features=["spotlight", "sphere", "direct"],
        scene=scene,
        sensors=_sensors(),
        rtrace_opts="-ab 0 -dj 1 -ds 0.02 -dt 0 -dc 1 -lr 0 -lw 1e-6",
        repeat=64,
    )
