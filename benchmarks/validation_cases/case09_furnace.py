"""09_furnace: a closed diffuse sphere (reflectance 0.5) lit from its centre."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

from tests.support.closed_forms import furnace_irradiance

from .common import sensor

L, r, R = 1.0e4, 0.02, 1.0  # source radiance and radius, sphere radius
SENSORS = (
    ("x0.5_towards", (0.5, 0, 0), (-1, 0, 0)),
    ("x0.5_away", (0.5, 0, 0), (1, 0, 0)),
    ("z-0.6_up", (0, 0, -0.6), (0, 0, 1)),
    ("z0.9_down", (0, 0, 0.9), (0, 0, -1)),
    ("diag_away", (0.3, 0.3, 0.3), (1, 0, 0)),
    ("tilt45_towards", (0, 0.6, 0), (0, -1, 1)),
    ("near_wall_away", (0, -0.95, 0), (0, -1, 0)),
)


def furnace(rho, name):
    """The case dict of the furnace of wall reflectance ``rho``."""
    scene = (
        "void plastic wall\n0\n0\n5 %g %g %g 0 0\n\n" % (rho, rho, rho)
        + "wall sphere shell\n0\n0\n4 0 0 0 %g\n\n" % R
        + "void light src\n0\n0\n3 %g %g %g\n\n" % (L, L, L)
        + "src sphere bulb\n0\n0\n4 0 0 0 %g\n" % r
    )
    sens = [sensor(lab, p, n, 179 * furnace_irradiance(rho, L, r, R, p, n),
                   "integrating-sphere closed form (rho=%g)" % rho)
            for lab, p, n in SENSORS]
    return dict(
        name=name,
        title="Furnace: closed diffuse sphere (rho %g) lit from its centre" % rho,
        description=f"Sphere of radius {R} m, plastic reflectance {rho} inside; a light sphere of "
        f"radius {r} m, radiance {L:g} W/sr/m2, at its centre. Every wall point receives the same "
        "irradiance, so the interreflected field is uniform: the "
        "integrating-sphere (furnace) case.",
        expected_source="E_w = pi L (r/R)^2 / (1 - rho (1 - (r/R)^2)) (the source sphere occludes "
        "(r/R)^2 of each wall point's view), L_w = rho E_w/pi, sensor E = pi L_w + (L - L_w) pi "
        "(r/d)^2 cos(alpha) when the source is in front (pi L_w when behind): the geometric series "
        "pi Le/(1-rho) of a furnace with Le = rho E_direct/pi.",
        tolerance="2% relative",
        features=["light", "sphere", "plastic", "interreflection", "furnace"],
        scene=scene,
        sensors=sens,
        rtrace_opts="-ab 40 -aa 0 -ad 1024 -as 0 -lr -40 -lw 1e-5 -dj 1 -ds 0.02 -dc 1",
        repeat=4,
    )


def make():
    return furnace(0.5, "09_furnace")
