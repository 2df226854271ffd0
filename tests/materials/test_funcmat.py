"""plasfunc, metfunc, transfunc, plasdata, metdata, transdata and BRTDfunc against rtrace.

Direct light only (-ab 0): a sun lights a floor seen from above, so the radiance is
(diffuse/pi + directional f(l)) * E_sun * cos for the material's own function f of the
light direction l; transmission is checked with the sun under a ceiling seen from below."""

from __future__ import annotations

import numpy as np
import pytest

from tests.modifiers.helpers import SUN, close, daylum_radiance, down_rays, rtrace, write

FLOOR = "floor polygon fl 0 0 12 -1 -1 0  6 -1 0  6 4 0  -1 4 0\n"
CAL = """refl(x, y, z) = (1 + A5 * x * Px / 6) * z / PI;
brtd(x, y, z) = 0.2 * abs(z) * (1 + 0.3 * Py) / PI;
lx(x, y, z) = x;   ly(x, y, z) = y;
dval(v, x, y, z) = v * abs(z);
rr = 0.1 * Px / 6;
"""
DATA = "2\n-1 1 3\n-1 1 3\n0.1 0.2 0.3\n0.4 0.5 0.6\n0.3 0.2 0.1\n"
PTS = [[0.3, 0.2], [1.1, 1.7], [2.5, 0.9], [3.7, 2.2], [4.5, 3.5], [5.5, 0.1]]

MATERIALS = {
    "plasfunc": "void plasfunc m 2 refl f.cal\n0\n5 .5 .4 .3 .2 .8\n",
    "metfunc": "void metfunc m 4 refl f.cal -rz 90\n0\n5 .6 .5 .2 .7 .8\n",
    "transfunc": "void transfunc m 2 brtd f.cal\n0\n6 .5 .5 .5 .1 .4 .5\n",
    "plasdata": "void plasdata m 5 dval d.dat f.cal lx ly\n0\n4 .5 .4 .3 .3\n",
    "metdata": "void metdata m 5 dval d.dat f.cal lx ly\n0\n4 .5 .4 .3 .6\n",
    "transdata": "void transdata m 5 dval d.dat f.cal lx ly\n0\n6 .5 .5 .5 .1 .4 .5\n",
    "BRTDfunc": "void BRTDfunc m 10 rr rr rr 0 0 0 brtd brtd brtd f.cal\n0\n"
                "9 .3 .2 .1 .05 .05 .05 .1 .1 .1\n",
    "BRTDfunc0": "void BRTDfunc m 10 0 0 0 0 0 0 0 0 0 .\n0\n9 .3 .5 .1 .05 .05 .05 .1 .1 .1\n",
}


@pytest.mark.parametrize("kind", sorted(MATERIALS))
def test_function_material_reflection_vs_rtrace(tmp_path, radiance, kind):
    scene = SUN + MATERIALS[kind].replace("void ", "void ", 1) + FLOOR.replace(
        "floor polygon", "m polygon")
    write(tmp_path, {"s.rad": scene, "f.cal": CAL, "d.dat": DATA})
    rays = down_rays(PTS)
    ref = rtrace(radiance, tmp_path, "s.rad", rays)
    got, err = daylum_radiance(tmp_path, "s.rad", rays, samples=4)
    assert np.all(ref > 0)
    assert np.all(close(got, ref, err, rel=0.005)), (got, ref)


@pytest.mark.parametrize("kind", ["transfunc", "BRTDfunc"])
def test_function_material_transmission_vs_rtrace(tmp_path, radiance, kind):
    """The sun above a ceiling at z = 3 seen from below: diffuse + directional transmission."""
    ceiling = "m polygon c 0 0 12 -1 -1 3  -1 4 3  6 4 3  6 -1 3\n"
    write(tmp_path, {"s.rad": SUN + MATERIALS[kind] + ceiling, "f.cal": CAL, "d.dat": DATA})
    pts = np.array(PTS, float)
    rays = np.column_stack([pts, np.zeros(len(pts)), np.zeros((len(pts), 2)),
                            np.ones(len(pts))])
    ref = rtrace(radiance, tmp_path, "s.rad", rays)
    got, err = daylum_radiance(tmp_path, "s.rad", rays, samples=4)
    assert np.all(ref > 0)
    assert np.all(close(got, ref, err, rel=0.005)), (got, ref)
