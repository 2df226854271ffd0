"""15_glow_maxrad: a glow panel with maxrad 1.5 m, sensors within and beyond maxrad."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

from tests.support.closed_forms import polygon_factor

from .common import poly, sensor

L, ZC = 100.0, 2.5
PANEL = [(-0.5, 0.5, ZC), (0.5, 0.5, ZC), (0.5, -0.5, ZC), (-0.5, -0.5, ZC)]


def _sensors():
    sens = []
    for lab, p, n in (
        ("within_1m_up", (0, 0, 1.5), (0, 0, 1)),
        ("within_offaxis", (0.6, 0.3, 1.6), (0, 0, 1)),
        ("within_tilted", (0.5, 0, 1.5), (-0.5, 0, 1)),
        ("beyond_2.5m_up", (0, 0, 0), (0, 0, 1)),
        ("beyond_offaxis", (1.5, 0, 0.5), (-0.5, 0, 1)),
        ("above_zero", (0, 0, 3), (0, 0, 1)),
    ):
        e = L * polygon_factor(p, n, PANEL) if p[2] < ZC else 0.0
        sens.append(sensor(lab, p, n, 179 * e,
                           "L * Lambert contour integral" if e else "behind the glow"))
    return sens


def make():
    scene = ("void glow panel_glow\n0\n0\n4 %g %g %g 1.5\n\n" % (L, L, L)
             + poly("panel_glow", "panel", PANEL))
    return dict(
        name="15_glow_maxrad",
        title="Glow panel with maxrad 1.5 m: same irradiance within and beyond maxrad",
        description="Glow polygon 1 x 1 m, radiance 100, facing down at z=2.5, maxrad "
        "1.5 m: a light "
        "source for points within 1.5 m of its centre, an ordinary bright surface (reached by "
        "interreflection sampling) beyond. Free space.",
        expected_source="E = L * (Lambert contour integral of the panel) "
        "everywhere (maxrad changes "
        "how the glow is sampled, not its radiance).",
        tolerance="2% relative (0.05 lux absolute for the zero sensor)",
        features=["glow", "maxrad", "polygon", "indirect_sampling"],
        scene=scene,
        sensors=_sensors(),
        rtrace_opts="-ab 1 -aa 0 -ad 65536 -as 0 -dj 1 -ds 0.02 -dc 1 -lr 0 -lw 1e-7",
        repeat=4,
    )
