"""Scene text pieces and the sensor record shared by the validation cases."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

from daylum.sky.make import GLOWS
from tests.support.closed_forms import unit


def sensor(label, p, n, e, basis, rel=0.02, abs_tol=0.05):
    """One sensor: position, unit normal, expected lux, where the value comes from and its
    tolerance (relative, and absolute in lux for sensors expecting zero)."""
    return dict(label=label, p=tuple(p), n=tuple(unit(n)), lux=e, basis=basis, rel=rel, abs=abs_tol)


def poly(mod, name, verts) -> str:
    vs = "\n".join("\t%s" % " ".join("%.10g" % c for c in v) for v in verts)
    return f"{mod} polygon {name}\n0\n0\n{3 * len(verts)}\n{vs}\n"


def box_room(mod, lo, hi, skip=()) -> str:
    """Inward-facing box faces (floor, roof, walls) as polygons; names in skip are left out."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    faces = {
        "floor": [(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)][::-1],
        "roof": [(x0, y0, z1), (x0, y1, z1), (x1, y1, z1), (x1, y0, z1)],
        "wall_x0": [(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)][::-1],
        "wall_x1": [(x1, y0, z0), (x1, y0, z1), (x1, y1, z1), (x1, y1, z0)],
        "wall_y0": [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)][::-1],
        "wall_y1": [(x0, y1, z0), (x1, y1, z0), (x1, y1, z1), (x0, y1, z1)],
    }
    return "".join(poly(mod, k, v) for k, v in faces.items() if k not in skip)


def holed_rect(mod, name, plane_pts, hole):
    """Four polygons making a rectangle with a rectangular hole, in a plane given by a
    function (u, v) -> xyz; plane_pts = (u0, u1, v0, v1), hole = (hu0, hu1, hv0, hv1)."""
    f, (u0, u1, v0, v1) = plane_pts
    hu0, hu1, hv0, hv1 = hole
    parts = [(u0, u1, v0, hv0), (u0, u1, hv1, v1), (u0, hu0, hv0, hv1), (hu1, u1, hv0, hv1)]
    out = ""
    for k, (a0, a1, b0, b1) in enumerate(parts):
        out += poly(mod, f"{name}_{k}", [f(a0, b0), f(a1, b0), f(a1, b1), f(a0, b1)])
    return out


# the black 4 x 4 x 3 m room of the opening cases (07, 07b, 08, 11, 12, 16)
ROOM_LO, ROOM_HI = (0.0, 0.0, 0.0), (4.0, 4.0, 3.0)

UNIFORM_SKY = """void glow sky_mat
0
0
4 {Ls} {Ls} {Ls} 0

sky_mat source sky
0
0
4 0 0 1 180

void glow ground_mat
0
0
4 {Lg} {Lg} {Lg} 0

ground_mat source ground
0
0
4 0 0 -1 180
"""

OVERCAST_SKY = """# CIE overcast sky as written by gensky -c (zenith {Lz}, ground {Lg} W/sr/m2)
void brightfunc skyfunc
2 skybr skybright.cal
0
3 2 {Lz} {Lg}
""" + GLOWS

# the overcast sky of the cases 07b and 08: zenith 20 W/sr/m2, ground 0.2 of the horizontal
# irradiance 7 pi Lz/9 over pi, rounded as written into the scene
OVERCAST_LZ = 20.0
OVERCAST_LG = float("%.6g" % (0.2 * 7 * OVERCAST_LZ / 9))

BLACK = "void plastic black\n0\n0\n5 0 0 0 0 0\n"
