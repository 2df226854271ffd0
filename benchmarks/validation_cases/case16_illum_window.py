"""16_illum_window: the roof opening of case 07 covered by an illum of the sky's radiance."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

from .case07_roof_opening import LS, WINDOW, Cover, roof_opening
from .common import poly


def make():
    cover = Cover(
        scene="void illum window_light\n0\n0\n3 %g %g %g\n\n" % (LS, LS, LS)
        + poly("window_light", "window", WINDOW[::-1]),
        title="Roof opening covered by an illum (void alternate) of the sky's radiance",
        features=("illum", "glow", "source", "sky", "window"),
        note="illum radiance = sky radiance, facing the room: the same E = L F as the open hole",
        rtrace_opts="-ab 1 -aa 0 -ad 4096 -as 0 -dj 1 -ds 0.02 -dt 0 -dc 1 -lr 0 -lw 1e-7",
        basis="L_illum * contour integral of the window",
    )
    return roof_opening("16_illum_window", cover)
