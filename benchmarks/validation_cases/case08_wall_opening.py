"""08_wall_opening: an unglazed wall opening in a black room, overcast sky and ground."""

from __future__ import annotations

from tests.support.closed_forms import rect_quadrature, skybright_overcast

from .common import (
    BLACK,
    OVERCAST_LG,
    OVERCAST_LZ,
    OVERCAST_SKY,
    ROOM_HI,
    ROOM_LO,
    box_room,
    holed_rect,
    sensor,
)

Y0, Y1, Z0, Z1 = 1.2, 2.8, 0.9, 2.1  # the opening in the x = 0 wall


def _sensors():
    f = skybright_overcast(OVERCAST_LZ, OVERCAST_LG)
    origin, eu, ev = (0, Y0, Z0), (0, Y1 - Y0, 0), (0, 0, Z1 - Z0)
    sens = []
    for lab, p, n in (
        ("desk_1m_up", (1, 2, 0.8), (0, 0, 1)),
        ("desk_2.5m_up", (2.5, 2, 0.8), (0, 0, 1)),
        ("desk_side_up", (0.5, 0.6, 0.8), (0, 0, 1)),
        ("facing_window", (2, 2, 1.5), (-1, 0, 0)),
        ("facing_window_corner", (3.5, 3.5, 1.2), (-1, 0, 0)),
        ("tilt_to_window", (1.5, 1.0, 1.0), (-1, 0.3, 0.5)),
        ("away_zero", (2, 2, 1.5), (1, 0, 0)),
    ):
        if lab.endswith("zero"):
            sens.append(sensor(lab, p, n, 0.0, "sees only black surfaces"))
            continue
        e = rect_quadrature(p, n, origin, eu, ev, f)
        sens.append(sensor(lab, p, n, 179 * e,
                           "quadrature over the window of the gensky -c sky/ground"))
    return sens


def make():
    Lz, Lg = OVERCAST_LZ, OVERCAST_LG
    scene = BLACK + "\n" + box_room("black", ROOM_LO, ROOM_HI, skip=("wall_x0",)) + "\n"
    scene += holed_rect("black", "wall_x0", (lambda u, v: (0.0, u, v), (0, 4, 0, 3)),
                        (Y0, Y1, Z0, Z1))
    scene += "\n" + OVERCAST_SKY.format(Lz=Lz, Lg=Lg)
    return dict(
        name="08_wall_opening",
        title="Opening in a wall (black room) under the CIE overcast sky",
        description="Closed 4 x 4 x 3 m black room with a 1.6 x 1.2 m unglazed opening in the x=0 "
        f"wall; gensky -c sky (zenith {Lz}, ground {Lg}) with sky and ground glows. The opening "
        "sees sky above and ground glow below the horizon.",
        expected_source="Gauss-Legendre (96 x 96) quadrature over the opening "
        "of L(w) cos_s cos_w / "
        "r^2 with L the skybright.cal overcast function (incl. horizon blend); black walls.",
        tolerance="2% relative (0.05 lux absolute for the zero sensor)",
        features=["glow", "source", "sky", "brightfunc", "opening", "indirect_sampling"],
        scene=scene,
        sensors=_sensors(),
        rtrace_opts="-ab 1 -aa 0 -ad 65536 -as 0 -lr 0 -lw 1e-7",
        repeat=4,
    )
