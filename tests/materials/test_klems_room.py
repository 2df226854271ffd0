"""A room lit through a Klems glazing (BSDF and aBSDF) by a uniform sky and the sun: daylum
grid sensors against rtrace -I on the same files.

The room (4 x 4 x 3 m, black inside so that only light through the window counts and two
bounces are converged in both tracers) has a 2 x 1.2 m window in the x = 0 wall, its normal
into the room and the Klems up vector along z. The glazing is a Klems matrix with a Gaussian
peak about the straight-through direction (width 3 or 9 degrees) over a Lambertian level.
rtrace runs with -st 0: at its default -st 0.15 it treats specular parts weaker than 0.15
as diffuse, which in this room moves sky light through a peaked window by about 10 %.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.materials.klems_xml import patch_centres, write_klems

SENSORS = np.array([[1, 2, 0.8, 0, 0, 1], [2.5, 1.5, 0.8, 0, 0, 1], [0.5, 2.2, 1.2, -1, 0, 0]])
SKY = "void glow skyglow 0 0 4 10 10 10 0\nskyglow source sky 0 0 4 0 0 1 180\n"
SUN = "void light solar 0 0 3 1e5 1e5 1e5\nsolar source sun 0 0 4 -0.6 0.3 0.74 0.5\n"


def _quad(name, p0, e1, e2, centre=(2, 2, 1.5), mod="wall"):
    p0, e1, e2 = (np.array(v, float) for v in (p0, e1, e2))
    pts = [p0, p0 + e1, p0 + e1 + e2, p0 + e2]
    if np.dot(np.cross(e1, e2), np.array(centre) - p0) < 0:
        pts = pts[::-1]                                 # normal into the room
    return f"{mod} polygon {name} 0 0 12 " + " ".join(f"{v:g}" for p in pts for v in p) + "\n"


def _room(glazing):
    s = "void plastic wall 0 0 5 0 0 0 0 0\n" + glazing
    s += _quad("floor", (0, 0, 0), (4, 0, 0), (0, 4, 0)) + _quad("ceil", (0, 0, 3), (4, 0, 0),
                                                                  (0, 4, 0))
    s += _quad("w2", (4, 0, 0), (0, 4, 0), (0, 0, 3)) + _quad("w3", (0, 0, 0), (4, 0, 0),
                                                              (0, 0, 3))
    s += _quad("w4", (0, 4, 0), (4, 0, 0), (0, 0, 3))
    s += _quad("a1", (0, 0, 0), (0, 4, 0), (0, 0, 0.9)) + _quad("a2", (0, 0, 2.1), (0, 4, 0),
                                                                (0, 0, 0.9))
    s += _quad("a3", (0, 0, 0.9), (0, 1, 0), (0, 0, 1.2)) + _quad("a4", (0, 3, 0.9),
                                                                  (0, 1, 0), (0, 0, 1.2))
    return s + _quad("glz", (0, 1, 0.9), (0, 2, 0), (0, 0, 1.2), mod="win")


@pytest.mark.parametrize("kind, width, light", [
    ("aBSDF", 3.0, SKY + SUN), ("BSDF", 9.0, SKY), ("BSDF", 9.0, SUN), ("aBSDF", 9.0, SKY)])
def test_room_behind_klems_window_vs_rtrace(tmp_path, radiance, kind, width, light):
    import daylum.drivers
    import daylum.scene
    c = patch_centres()
    ang = np.degrees(np.arccos(np.clip(c @ c.T, -1, 1)))
    m = 0.05 + 3.0 * np.exp(-(ang / width) ** 2)
    write_klems(tmp_path / "g.xml", {"Transmission Front": m, "Transmission Back": m.T})
    glazing = ("void aBSDF win 5 g.xml 0 0 1 .\n0\n0\n" if kind == "aBSDF" else
               "void BSDF win 6 0 g.xml 0 0 1 .\n0\n0\n")
    (tmp_path / "room.rad").write_text(_room(glazing) + light)
    (tmp_path / "room.oct").write_bytes(radiance("oconv", "room.rad", cwd=tmp_path, text=False))
    rep = 6
    inp = "".join(" ".join(map(str, s)) + "\n" for s in SENSORS for _ in range(rep))
    out = radiance("rtrace", "-h", "-I", "-ab", "2", "-ad", "1024", "-as", "0", "-aa", "0",
                   "-lw", "1e-7", "-st", "0", "room.oct", input=inp, cwd=tmp_path)
    g = np.array([float(ln.split()[1]) for ln in out.splitlines() if ln]).reshape(-1, rep)
    ref, rerr = g.mean(axis=1), g.std(axis=1, ddof=1) / np.sqrt(rep)
    res = daylum.drivers.irradiance(daylum.scene.load(tmp_path / "room.rad"), SENSORS,
                                  samples=2048, bounces=2, workers=1, seed=1, target_error=0)
    got, gerr = res.rgb[:, 1], res.rgb_stderr[:, 1]
    assert np.all(ref > 0)
    tol = 4 * np.hypot(gerr, rerr) + 0.01 * ref
    assert np.all(np.abs(got - ref) <= tol), (got, gerr, ref, rerr)
