"""Shadow rays through function materials (daylum/trace/shadow.py), against rtrace -ab 0 and
a closed form.

A sensor 1 m below (or above) a large horizontal sheet lit by the sun sees only what shadow
rays carry through the sheet at -ab 0. rtrace passes them through BRTDfunc with its
straight-transmission expressions (evaluated for the shadow ray: Dz, CrP.. of a pattern) and
stops them at transfunc/transdata whatever their tspec.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.modifiers.helpers import write

OMEGA_SUN = 2 * np.pi * (1 - np.cos(np.radians(0.25)))
SHEET = "m polygon p 0 0 12 -30 -30 0  30 -30 0  30 30 0  -30 30 0\n"
CAL = "fb(x,y,z) = 0.2 + 0.1*x;\nstripe = if(sin(3*Px), 0.9, 0.4);\n"
MATS = {
    "brtd_const": "void BRTDfunc m 10 0 0 0 0.3 0.2 0.1 0 0 0 f.cal 0 9 0 0 0 0 0 0 0.1 0.1 0.1\n",
    "brtd_expr": "void colorfunc pat 4 stripe stripe stripe f.cal 0 0\n"
                 "pat BRTDfunc m 10 0 0 0 0.3*Dz*Dz 0.5*CrP fb(1,0,0) 0 0 0 f.cal 0 9 "
                 "0 0 0 0 0 0 0 0 0\n",
    "transfunc": "void transfunc m 2 fb f.cal 0 6 0.8 0.8 0.8 0 0.6 1\n",
}


def _sun(d):
    return (f"void light solar 0 0 3 1000 1000 1000\n"
            f"solar source sun 0 0 4 {d[0]:.12g} {d[1]:.12g} {d[2]:.12g} 0.5\n")


def _daylum(folder, sensors, **kw):
    import daylum.drivers
    import daylum.scene
    sc = daylum.scene.load(folder / "s.rad")
    res = daylum.drivers.irradiance(sc, np.asarray(sensors, float), workers=1, seed=2, **kw)
    return res.rgb, res.rgb_stderr


@pytest.mark.parametrize("name", sorted(MATS))
@pytest.mark.parametrize("side", [+1, -1])
def test_shadow_rays_through_function_materials_vs_rtrace(tmp_path, radiance, name, side):
    sun = np.array([0.3, 0.2, side * 1.0])
    sun /= np.linalg.norm(sun)
    write(tmp_path, {"f.cal": CAL, "s.rad": _sun(sun) + MATS[name] + SHEET})
    sensors = [[0.1, 0.2, -side, 0, 0, side], [0.7, -0.4, -side, 0, 0, side]]
    oct_ = radiance("oconv", "s.rad", cwd=tmp_path, text=False)
    (tmp_path / "s.oct").write_bytes(oct_)
    inp = "".join(" ".join(map(str, s)) + "\n" for s in sensors)
    out = radiance("rtrace", "-h", "-I", "-ab", "0", "-lw", "1e-9", "s.oct", input=inp,
                   cwd=tmp_path)
    ref = np.array([[float(x) for x in ln.split()[:3]] for ln in out.splitlines() if ln])
    got, _ = _daylum(tmp_path, sensors, samples=4, direct_only=True)
    assert np.allclose(got, ref, rtol=0.002, atol=1e-9), (got, ref)
    if name == "transfunc":
        assert np.all(ref == 0)
    else:
        assert np.all(ref[:, 0] > 0)


def test_brtdfunc_straight_transmission_counted_once(tmp_path):
    """BRTDfunc with only straight transmission t = 0.3 (no diffuse, no directional part):
    E = t * E_sun * cos(theta), the same with bounces (the path that passes straight through
    and finds the sun must not add to the shadow ray's share)."""
    sun = np.array([0.3, 0.2, 1.0])
    sun /= np.linalg.norm(sun)
    mat = "void BRTDfunc m 10 0 0 0 0.3 0.3 0.3 0 0 0 . 0 9 0 0 0 0 0 0 0 0 0\n"
    write(tmp_path, {"s.rad": _sun(sun) + mat + SHEET})
    want = 0.3 * 1000 * OMEGA_SUN * sun[2]
    for kw in ({"direct_only": True, "samples": 4}, {"bounces": 3, "samples": 64}):
        got, err = _daylum(tmp_path, [[0, 0, -1, 0, 0, 1]], **kw)
        assert abs(got[0, 1] / want - 1) < 0.002, (kw, got[0, 1] / want)
