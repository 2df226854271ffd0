"""11_glass_window: the roof opening of case 07 glazed (glass tn 0.96, n 1.52)."""

from __future__ import annotations

from tests.support.closed_forms import glass_transmission

from .case07_roof_opening import WINDOW, Cover, roof_opening
from .common import poly


def make():
    cover = Cover(
        scene="void glass pane\n0\n0\n3 0.96 0.96 0.96\n\n" + poly("pane", "window", WINDOW),
        title="Glazed roof opening (glass tn=0.96) in a black room under a uniform sky",
        features=("glow", "source", "sky", "glass", "window"),
        note="glass transmittance tau(theta) of Radiance's thin-pane model (tn 0.96, n 1.52)",
        tau=glass_transmission(0.96),
    )
    return roof_opening("11_glass_window", cover)
