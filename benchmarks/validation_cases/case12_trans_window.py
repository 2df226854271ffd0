"""12_trans_window: the roof opening of case 07 covered by a trans window (60 % straight,
40 % diffuse transmission)."""

# ruff: noqa: UP031  (printf-style formats mirror the Radiance file formats written here)
from __future__ import annotations

from .case07_roof_opening import WINDOW, Cover, roof_opening
from .common import poly


def make():
    c, t = 0.8, 0.7  # colour and transmission; tspec 0.6
    cover = Cover(
        scene="void trans diffuser\n0\n0\n7 %g %g %g 0 0 %g 0.6\n\n" % (c, c, c, t)
        + poly("diffuser", "window", WINDOW),
        title="Roof opening with a trans window (60 % specular, 40 % diffuse transmission)",
        features=("glow", "source", "sky", "trans", "window", "interreflection"),
        note="trans 0.8 grey, spec 0, trans 0.7, tspec 0.6: straight part 0.8*0.7*0.6 L; "
        "the diffuse part's inside radiance is 0.8*0.7*0.4*(pi L)/pi; together 0.56 L seen "
        "over the window (the pane sees only the uniform sky above it)",
        rtrace_opts="-ab 2 -aa 0 -ad 16384 -as 0 -lr 0 -lw 1e-7",
        factor=c * t,
        basis="0.56 L * contour integral of the window",
    )
    return roof_opening("12_trans_window", cover)
