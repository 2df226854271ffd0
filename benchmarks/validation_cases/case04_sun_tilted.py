"""04_sun_tilted: the distant sun (0.533 deg) on horizontal, tilted and vertical planes."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

import math

import numpy as np

from tests.support.closed_forms import cap_factor, lux, unit

from .common import sensor

ALT, AZ, ANG = math.radians(40), math.radians(-60), 0.533
L = np.array([6.0e6, 5.5e6, 5.0e6])
D = np.array([math.cos(ALT) * math.cos(AZ), math.cos(ALT) * math.sin(AZ), math.sin(ALT)])


def _normals():
    """(label, normal) of the sensors; None: 95 degrees from the sun direction."""
    h = np.array([math.cos(AZ), math.sin(AZ), 0.0])  # horizontal towards the sun
    side = np.array([-math.sin(AZ), math.cos(AZ), 0.0])
    up = np.array([0, 0, 1.0])

    def tilt(b, towards):
        return math.cos(b) * up + math.sin(b) * towards

    return (
        ("horizontal_up", up),
        ("normal_to_sun", D),
        ("tilt30_towards", tilt(math.radians(30), h)),
        ("tilt30_away", tilt(math.radians(30), -h)),
        ("tilt60_side", tilt(math.radians(60), side)),
        ("vertical_facing_sun_az", h),
        ("vertical_az+60", math.cos(math.radians(60)) * h + math.sin(math.radians(60)) * side),
        ("tilt75_away", tilt(math.radians(75), -h)),
        ("facing_down_zero", -up),
        ("behind_95deg_zero", math.cos(math.radians(95)) * D
         + math.sin(math.radians(95)) * unit(np.cross(D, side))),
    )


def _sensors():
    delta = math.radians(ANG / 2)
    sens = []
    for lab, n in _normals():
        n = unit(n)
        a = math.acos(np.clip(n @ D, -1, 1))
        if a + delta <= math.pi / 2:
            e = lux(L * cap_factor(delta, a))
            basis = "pi sin^2(delta) cos(alpha) L (sun disk in front)"
        else:
            assert a - delta >= math.pi / 2
            e, basis = 0.0, "sun behind the sensor plane"
        sens.append(sensor(lab, (0, 0, 0), n, e, basis))
    return sens


def make():
    scene = ("void light solar\n0\n0\n3 %g %g %g\n\n" % tuple(L)
             + "solar source sun\n0\n0\n4 %.12g %.12g %.12g %g\n" % (*D, ANG))
    return dict(
        name="04_sun_tilted",
        title="Distant sun (source 0.533 deg) on horizontal, tilted and vertical planes",
        description="Sun as 'light' + 'source' (0.533 deg, coloured radiance "
        "6e6/5.5e6/5e6 W/sr/m2) "
        "at altitude 40 deg, azimuth -60 deg from +x; no geometry. Sensors horizontal, "
        "normal to the "
        "sun, tilted towards/away/sideways, vertical, and two facing away (expected 0).",
        expected_source="Exact: a uniform disk of half angle delta at angle alpha from the normal, "
        "entirely in front, gives E = L pi sin^2(delta) cos(alpha) (Radiance's L*omega*cos with "
        "omega = 2 pi (1 - cos delta) differs by 5e-6).",
        tolerance="2% relative (0.05 lux absolute for the zero sensors)",
        features=["light", "source", "distant", "direct"],
        scene=scene,
        sensors=_sensors(),
        rtrace_opts="-ab 0 -dj 0 -ds 0 -dt 0 -dc 1 -lr 0 -lw 1e-6",
        repeat=1,
    )
