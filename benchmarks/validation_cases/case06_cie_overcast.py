"""06_cie_overcast: the gensky -c sky on an unobstructed plane, tilted, vertical and down."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

import math

from tests.support.closed_forms import hemisphere_quadrature, skybright_overcast

from .common import OVERCAST_LG, OVERCAST_LZ, OVERCAST_SKY, sensor


def _sensors(Lz, Lg):
    f = skybright_overcast(Lz, Lg)
    eh = 7 * math.pi * Lz / 9
    sens = []
    for lab, p, n in (
        ("up", (0, 0, 0), (0, 0, 1)),
        ("up_far", (50, -20, 3), (0, 0, 1)),
        ("tilt30_n", (0, 0, 0), (0, math.sin(math.radians(30)), math.cos(math.radians(30)))),
        ("tilt60_e", (0, 0, 0), (math.sin(math.radians(60)), 0, math.cos(math.radians(60)))),
        ("vertical_n", (0, 0, 0), (0, 1, 0)),
        ("vertical_sw", (1, 2, 3), (-1, -1, 0)),
        ("tilt120", (0, 0, 0), (math.sin(math.radians(120)), 0, math.cos(math.radians(120)))),
        ("down", (0, 0, 0), (0, 0, -1)),
    ):
        e = hemisphere_quadrature(n, f)
        basis = "quadrature of the gensky -c sky (skybright.cal incl. horizon blend)"
        if lab.startswith("up"):
            basis += "; CIE closed form 7 pi Lz/9 = %.6g lux (blend -0.14%%)" % (179 * eh)
        sens.append(sensor(lab, p, n, 179 * e, basis))
    return sens


def make():
    Lz, Lg = OVERCAST_LZ, OVERCAST_LG
    return dict(
        name="06_cie_overcast",
        title="CIE overcast sky (gensky -c) on an unobstructed plane: 7 pi Lz/9",
        description=f"gensky -c sky written out (brightfunc skybright.cal, zenith {Lz}, ground "
        f"{Lg} W/sr/m2), white sky and ground glows as in gensky's usage; no geometry. Sensors "
        "horizontal, tilted, vertical and facing down.",
        expected_source="CIE overcast L = Lz (1+2 cos theta)/3 gives E_h = 7 pi Lz/9; "
        "every sensor's "
        "expected value is a Gauss-Legendre quadrature over its hemisphere of the sky function "
        "exactly as skybright.cal defines it (the (Dz+1.01)^+-10 horizon blend with the ground "
        "brightness lowers E_h by 0.14 % against 7 pi Lz/9).",
        tolerance="2% relative",
        features=["glow", "source", "sky", "brightfunc", "cal"],
        scene=OVERCAST_SKY.format(Lz=Lz, Lg=Lg),
        sensors=_sensors(Lz, Lg),
        rtrace_opts="-ab 1 -aa 0 -ad 16384 -as 0 -lr 0 -lw 1e-7",
        repeat=4,
        notes="The sky glows have maxrad 0: reached only through -ab sampling in Radiance.",
    )
