"""Patterns modifying emitters: constant brightfunc, colorfunc, and gensky's CIE skies."""

from __future__ import annotations

import numpy as np
import pytest

from daylum.sky.make import GLOWS
from tests.trace.tracehelp import daylum_lux, rtrace_lux, write_scene


def test_brightfunc_and_colorfunc_scale_a_glow(tmp_path):
    """A uniform glow sky (L = 4) modified by brightfunc 0.5 and colorfunc (1, 0.5, 0.25):
    E = pi L 0.5 (R, G/2, B/4) per channel (closed form)."""
    p = write_scene(tmp_path, """
void brightfunc half
2 0.5 .
0
0
half colorfunc tint
4 1 0.5 0.25 .
0
0
tint glow g
0
0
4 4 4 4 0
g source sky
0
0
4 0 0 1 180
""")
    import daylum.drivers
    import daylum.scene
    res = daylum.drivers.irradiance(daylum.scene.load(p), [[0, 0, 0, 0, 0, 1]], samples=64,
                                  workers=1)
    assert np.allclose(res.rgb[0], np.pi * 4 * 0.5 * np.array([1, 0.5, 0.25]), rtol=1e-6)


@pytest.mark.radiance
@pytest.mark.parametrize("sky", ["-c -B 55.866", "+i -B 40 -R 60", "+s -a 50 -o 0 -m 0"])
def test_gensky_skies_vs_rtrace(tmp_path, radiance, sky):
    """gensky skies (CIE overcast, intermediate, sunny with sun) on skybright.cal through
    daylum.cal: sensors up, tilted and vertical agree with rtrace -ab 1 (the overcast sky
    with -B 55.866 gives 10,000 lux horizontal, up to gensky's integration)."""
    p = write_scene(tmp_path, f"\n!gensky 6 21 10 {sky}\n" + GLOWS)
    pts = [[0, 0, 0, 0, 0, 1], [0, 0, 0, 0, -1, 0], [0, 0, 0, 0.5, 0.5, 0.7071], [0, 0, 0, 1, 0, 0]]
    lux, err = daylum_lux(p, pts, samples=4096)
    ref = rtrace_lux(radiance, p, pts, "-ab", "1", "-ad", "16384", "-aa", "0", "-as", "0",
                     "-lw", "1e-7")
    assert np.all(np.abs(lux - ref) < 0.015 * ref + 4 * err), (lux, ref, err)
    if sky.startswith("-c"):
        assert abs(lux[0] - 10000) < 0.02 * 10000
