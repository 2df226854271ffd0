"""A room behind Klems glazing: daylum grid against rtrace -I, values, errors and times.

The room of tests/modifiers/test_klems_room.py (4 x 4 x 3 m, black inside, a 2 x 1.2 m
window in the x = 0 wall), uniform sky (L = 10) and sun, three sensors. Glazings: aBSDF
with a 3 degree peak and BSDF with a 9 degree peak over a Lambertian level 0.05 (Klems
Full, written here). For each: rtrace -ab 2 -ad 1024 -aa 0 -st 0 (6 runs per sensor, mean
and standard error) and daylum --bounces 2 at 2048 paths per sensor, with patch-importance
sampling on (the default) and off (cosine sampling only, the earlier method), so the gain
is seen at equal paths and time. Run: python benchmarks/klems_room.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # repository root: tests.support
from tests.support.radiance_ref import run_radiance  # noqa: E402

WORK = Path(__file__).parent / "_work" / "klems_room"
SENSORS = np.array([[1, 2, 0.8, 0, 0, 1], [2.5, 1.5, 0.8, 0, 0, 1], [0.5, 2.2, 1.2, -1, 0, 0]])
LIGHT = ("void glow skyglow 0 0 4 10 10 10 0\nskyglow source sky 0 0 4 0 0 1 180\n"
         "void light solar 0 0 3 1e5 1e5 1e5\nsolar source sun 0 0 4 -0.6 0.3 0.74 0.5\n")


def _glazing(kind, width):
    from tests.modifiers.test_klems_room import _room

    from tests.materials.klems_xml import patch_centres, write_klems

    c = patch_centres()
    ang = np.degrees(np.arccos(np.clip(c @ c.T, -1, 1)))
    m = 0.05 + 3.0 * np.exp(-(ang / width) ** 2)
    write_klems(WORK / "g.xml", {"Transmission Front": m, "Transmission Back": m.T})
    mat = ("void aBSDF win 5 g.xml 0 0 1 .\n0\n0\n" if kind == "aBSDF" else
           "void BSDF win 6 0 g.xml 0 0 1 .\n0\n0\n")
    (WORK / "room.rad").write_text(_room(mat) + LIGHT)


def _rtrace():
    (WORK / "room.oct").write_bytes(run_radiance("oconv", "room.rad", cwd=WORK, text=False))
    rep = 6
    inp = "".join(" ".join(map(str, s)) + "\n" for s in SENSORS for _ in range(rep))
    t0 = time.perf_counter()
    out = run_radiance("rtrace", "-h", "-I", "-ab", "2", "-ad", "1024", "-as", "0", "-aa", "0",
                       "-lw", "1e-7", "-st", "0", "room.oct", input=inp, cwd=WORK)
    dt = time.perf_counter() - t0
    g = np.array([float(ln.split()[1]) for ln in out.splitlines() if ln]).reshape(-1, rep)
    return g.mean(axis=1), g.std(axis=1, ddof=1) / np.sqrt(rep), dt


def _daylum(q):
    import daylum.drivers
    import daylum.materials.klems as klems
    import daylum.scene
    klems.Q_PATCH = q
    sc = daylum.scene.load(WORK / "room.rad")
    t0 = time.perf_counter()
    r = daylum.drivers.irradiance(sc, SENSORS, samples=2048, bounces=2, workers=1, seed=1,
                                target_error=0)
    return r.rgb[:, 1], r.rgb_stderr[:, 1], time.perf_counter() - t0


def main() -> int:
    WORK.mkdir(parents=True, exist_ok=True)
    print(f"{'glazing':16} {'sensor':>6} {'rtrace':>16} {'daylum':>16} {'cosine only':>16}")
    for kind, width in (("aBSDF", 3.0), ("BSDF", 9.0)):
        _glazing(kind, width)
        ref, rerr, tr = _rtrace()
        got, gerr, td = _daylum(0.8)
        cos, cerr, tc = _daylum(0.0)
        for i in range(len(SENSORS)):
            print(f"{kind + f' {width:g} deg':16} {i:6d} {ref[i]:8.3f} +-{rerr[i]:6.3f} "
                  f"{got[i]:8.3f} +-{gerr[i]:6.3f} {cos[i]:8.3f} +-{cerr[i]:6.3f}")
        print(f"{'':16} {'time':>6} {tr:15.1f}s {td:15.1f}s {tc:15.1f}s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
