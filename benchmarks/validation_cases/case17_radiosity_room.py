"""17_radiosity_room: a closed box room lit by a ceiling panel, against an independent patch
radiosity solution (benchmarks/radiosity.py)."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

import numpy as np
from radiosity import ROOM, sensor_irradiance, solve

from .common import box_room, holed_rect, poly, sensor

SENSORS = [
    ("desk_centre_up", (2.0, 1.5, 0.8), (0, 0, 1)),
    ("desk_corner_up", (0.5, 0.5, 0.8), (0, 0, 1)),
    ("desk_far_up", (3.5, 2.5, 0.8), (0, 0, 1)),
    ("floor_up", (1.0, 2.0, 0.0), (0, 0, 1)),
    ("vertical_+x", (2.0, 1.5, 1.2), (1, 0, 0)),
    ("vertical_-y_near_wall", (1.0, 2.8, 1.5), (0, -1, 0)),
    ("facing_floor", (2.0, 1.5, 0.8), (0, 0, -1)),
    ("facing_ceiling_corner", (3.8, 0.2, 2.3), (-0.5, 0.5, 0.7)),
]


def _scene():
    (x0, y0, z0), (x1, y1, z1) = ROOM["lo"], ROOM["hi"]
    (px0, py0), (px1, py1) = ROOM["panel"]
    L, rho = ROOM["L"], ROOM["rho"]
    scene = "".join(
        "void plastic %s\n0\n0\n5 %g %g %g 0 0\n\n" % (m, r, r, r)
        for m, r in (("floor_mat", rho[0]), ("ceiling_mat", rho[1]), ("wall_mat", rho[2])))
    scene += "void light panel_mat\n0\n0\n3 %g %g %g\n\n" % (L, L, L)
    floor = [(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)][::-1]
    scene += poly("floor_mat", "floor", floor)
    scene += holed_rect("ceiling_mat", "ceiling", (lambda u, v: (u, v, z1), (x0, x1, y0, y1)),
                        (px0, px1, py0, py1))
    scene += box_room("wall_mat", ROOM["lo"], ROOM["hi"], skip=("floor", "roof"))
    scene += poly("panel_mat", "panel", [(px0, py0, z1), (px0, py1, z1), (px1, py1, z1),
                                         (px1, py0, z1)])
    return scene


def _sensors():
    # Richardson extrapolation from 0.25 m and 0.125 m patches (second order: measured
    # ratios of successive differences 3.3-3.6 from 0.5 m down)
    res = []
    for size in (0.25, 0.125):
        B, patches, _ = solve(ROOM["lo"], ROOM["hi"], size, ROOM["panel"], ROOM["L"],
                              ROOM["rho"], order=3)
        res.append([sensor_irradiance(p, n, B, patches) for _, p, n in SENSORS])
    coarse, fine = np.array(res)
    best = fine + (fine - coarse) / 3.0
    return [sensor(lab, p, n, 179 * e, "patch radiosity (0.125 m, Richardson; step %.2f%%)"
                   % (100 * abs(f - c) / max(f, 1e-300)))
            for (lab, p, n), e, f, c in zip(SENSORS, best, fine, coarse)]


def make():
    return dict(
        name="17_radiosity_room",
        title="Closed room lit by a ceiling panel: interreflection against a radiosity solution",
        description="Box room 4 x 3 x 2.5 m, floor reflectance 0.2, walls 0.5, ceiling 0.7 "
        "(plastic, grey, no specular), closed; a 1 x 1 m light panel (radiance %g W/sr/m2) in "
        "the ceiling, facing down. Sensors on the work plane, vertical, facing the floor and "
        "a ceiling corner." % ROOM["L"],
        expected_source="Independent patch radiosity (benchmarks/radiosity.py): the six faces "
        "cut into square patches of uniform radiosity, form factors from exact point-to-"
        "rectangle contour integrals averaged by Gauss-Legendre over the emitting patch (row "
        "sums 1 to 1e-12), (I - rho F) B = B_e solved directly; sensor E = sum_j B_j/pi * "
        "exact clipped factor. 0.25 and 0.125 m patches, Richardson-extrapolated (the "
        "extrapolation step is at most 0.2 %).",
        tolerance="2% relative",
        features=["light", "polygon", "plastic", "interreflection", "closed_room"],
        scene=_scene(),
        sensors=_sensors(),
        rtrace_opts="-ab 12 -aa 0 -ad 4096 -as 0 -lr -12 -lw 1e-5 -dj 1 -ds 0.02 -dc 1",
        repeat=4,
    )
