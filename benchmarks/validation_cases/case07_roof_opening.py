"""07_roof_opening: an unglazed 1 x 1 m roof opening in a black room under a uniform sky.

The same room, opening and sensors serve the overcast variant (07b) and the covered openings
(11 glass, 12 trans, 16 illum): each of those files describes its sky or its ``Cover`` and
calls ``roof_opening``.
"""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tests.support.closed_forms import polygon_factor, rect_quadrature, skybright_overcast

from .common import (
    BLACK,
    OVERCAST_LG,
    OVERCAST_LZ,
    OVERCAST_SKY,
    ROOM_HI,
    ROOM_LO,
    UNIFORM_SKY,
    box_room,
    holed_rect,
    sensor,
)

HOLE = (1.5, 2.5, 1.0, 2.0)  # x0, x1, y0, y1 in the roof plane z = 3
WINDOW = [(1.5, 1.0, 3.0), (2.5, 1.0, 3.0), (2.5, 2.0, 3.0), (1.5, 2.0, 3.0)]
LS, LG = 10.0, 2.0  # radiance of the uniform sky and of the ground glow (W/sr/m2)
SENSORS = (
    ("desk_under_hole_up", (2, 1.5, 0.8), (0, 0, 1)),
    ("desk_corner_up", (0.5, 3.5, 0.8), (0, 0, 1)),
    ("desk_x3.5_up", (3.5, 0.5, 0.8), (0, 0, 1)),
    ("z2_under_hole_up", (2, 1.5, 2.0), (0, 0, 1)),
    ("tilt45_-y", (2, 3, 1.5), (0, -1, 1)),
    ("wall_y3.9_-y", (2, 3.9, 2.0), (0, -1, 0)),
    ("down_zero", (2, 1.5, 0.8), (0, 0, -1)),
)


@dataclass(frozen=True)
class Cover:
    """What closes the opening (nothing by default) and how it changes the expected values."""

    scene: str = ""  # the cover's modifier and polygon
    title: str = "Opening in a roof (black room) under a uniform sky: E = L * form factor"
    features: tuple = ("glow", "source", "sky", "opening", "indirect_sampling")
    note: str = ""  # one sentence for the description and the expected source
    rtrace_opts: str = "-ab 1 -aa 0 -ad 65536 -as 0 -lr 0 -lw 1e-7"
    tau: Callable | None = None  # transmittance as a function of the incidence cosine
    factor: float = 1.0  # radiance seen through the cover / the sky's
    basis: str = "L * Lambert contour integral of the opening"


def _expected(p, n, cover, radiance):
    """(lux, basis) of one sensor; radiance is None for the uniform sky."""
    if radiance is None and cover.tau is None:
        return 179 * (LS * polygon_factor(p, n, WINDOW) * cover.factor), cover.basis
    e = rect_quadrature(
        p,
        n,
        WINDOW[0],
        np.subtract(WINDOW[1], WINDOW[0]),
        np.subtract(WINDOW[3], WINDOW[0]),
        radiance or (lambda w: np.full(len(w), LS)),
        transmit=cover.tau,
    )
    basis = (
        "quadrature over the opening of the sky function"
        if cover.tau is None
        else "quadrature over the window of L tau(theta) cos cos/r^2"
    )
    return 179 * e, basis


def roof_opening(name, cover=Cover(), sky="uniform"):
    """The case dict of the roof opening closed by ``cover`` under the ``sky`` ("uniform"
    of LS, or "overcast": the gensky -c sky of common.OVERCAST_SKY)."""
    scene = BLACK + "\n" + box_room("black", ROOM_LO, ROOM_HI, skip=("roof",)) + "\n"
    scene += holed_rect("black", "roof", (lambda u, v: (u, v, 3.0), (0, 4, 0, 4)), HOLE) + "\n"
    scene += cover.scene
    if sky == "uniform":
        scene += "\n" + UNIFORM_SKY.format(Ls=LS, Lg=LG)
        radiance = None
    else:
        scene += "\n" + OVERCAST_SKY.format(Lz=OVERCAST_LZ, Lg=OVERCAST_LG)
        radiance = skybright_overcast(OVERCAST_LZ, OVERCAST_LG)
    sens = []
    for lab, p, n in SENSORS:
        if lab.endswith("zero"):
            sens.append(sensor(lab, p, n, 0.0, "sees only black surfaces"))
            continue
        sens.append(sensor(lab, p, n, *_expected(p, n, cover, radiance)))
    note = cover.note
    return dict(
        name=name,
        title=cover.title,
        description="Closed 4 x 4 x 3 m room, every surface black (plastic 0), with a 1 x 1 m "
        "opening in the roof at x 1.5-2.5, y 1-2. "
        + (note + ". " if note else "")
        + "Sensors at desk height, higher up, tilted, on a wall, and one facing the black floor.",
        expected_source=(
            "E = L * (Lambert contour integral of the opening polygon)"
            if radiance is None and cover.tau is None
            else "Gauss-Legendre (96 x 96) quadrature over the opening "
            "of L(w) [tau(theta)] cos_s cos_w / r^2"
        )
        + (" with " + note if note else "")
        + "; black walls, so there is no interreflection.",
        tolerance="2% relative (0.05 lux absolute for the zero sensor)",
        features=list(cover.features),
        scene=scene,
        sensors=sens,
        rtrace_opts=cover.rtrace_opts,
        repeat=4,
    )


def make():
    return roof_opening("07_roof_opening")
