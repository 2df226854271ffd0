"""Cost of patterns and mixtures per ray: daylum against real rtrace, in the same run.

Three scenes, each traced with N camera rays (default 100,000), direct light only (-ab 0):

1. plain: rays down at a plastic floor lit by a sun (the baseline);
2. mixfunc: the floor is a mixfunc of two plastics (coefficient from a .cal expression);
3. brightfunc sky: rays up into a glow sky modified by a brightfunc (gensky-like CIE clear
   sky written in .cal), compared with the same rays into a plain glow sky.

Printed: microseconds per ray for daylum and rtrace and the ratios pattern/plain, so the
overhead of evaluating a function on every ray is seen beside Radiance's own overhead.
Times are the best of 3 runs (daylum: one process, after a warm-up call that compiles).
Run: python benchmarks/patterns.py [N]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from ray_timing import time_daylum, time_rtrace  # noqa: E402

WORK = Path(__file__).parent / "_work" / "patterns"
SUN = "void light solar 0 0 3 1000 1000 1000\nsolar source sun 0 0 4 0.3 0.2 1 0.5\n"
FLOOR = "polygon fl 0 0 12 -50 -50 0  50 -50 0  50 50 0  -50 50 0\n"
SKYCAL = """sx : 0.4; sy : -0.5; sz : sqrt(1 - sx*sx - sy*sy);
cosg = Dx*sx + Dy*sy + Dz*sz;
gam = Acos(cosg);
zs : Acos(sz);
indic(g, cz) = (0.91 + 10*exp(-3*g) + 0.45*cos(g)*cos(g)) * (1 - exp(-0.32/cz));
norm : (0.91 + 10*exp(-3*zs) + 0.45*sz*sz) * (1 - exp(-0.32));
skybr = if(Dz, indic(gam, Dz + 0.01) / norm, 0);
"""
SCENES = {
    "plain": SUN + "void plastic m 0 0 5 .5 .5 .5 0 0\nm " + FLOOR,
    "mixfunc": SUN + "void plastic a 0 0 5 .7 .1 .1 0 0\nvoid plastic b 0 0 5 .1 .1 .7 0 0\n"
               "void mixfunc m 4 a b c mix.cal\n0\n0\nm " + FLOOR,
    "glow sky": "void glow g 0 0 4 1 1 1 0\ng source sky 0 0 4 0 0 1 180\n",
    "brightfunc sky": "void brightfunc p 2 skybr sky.cal\n0\n0\n"
                      "p glow g 0 0 4 1 1 1 0\ng source sky 0 0 4 0 0 1 180\n",
}
FILES = {"mix.cal": "c = 0.5 + 0.5 * sin(Px) * cos(Py);\n", "sky.cal": SKYCAL}


def rays(kind: str, n: int) -> np.ndarray:
    rng = np.random.default_rng(1)
    if "sky" in kind:
        d = rng.normal(size=(n, 3))
        d[:, 2] = np.abs(d[:, 2]) + 0.05
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        return np.column_stack([np.zeros((n, 3)), d])
    xy = rng.uniform(-20, 20, (n, 2))
    return np.column_stack([xy, np.full(n, 5.0), np.zeros(n), np.zeros(n), -np.ones(n)])


def main(n: int) -> None:
    WORK.mkdir(parents=True, exist_ok=True)
    for name, text in FILES.items():
        (WORK / name).write_text(text)
    for name, text in SCENES.items():
        (WORK / f"{name.replace(' ', '_')}.rad").write_text(text)
    res = {}
    for name in SCENES:
        r = rays(name, n)
        res[name] = (time_daylum(WORK, name, r) / n * 1e6, time_rtrace(WORK, name, r) / n * 1e6)
    print(f"{n} rays per scene, direct light only, best of 3")
    print(f"{'scene':16s} {'daylum us/ray':>14s} {'rtrace us/ray':>14s} {'daylum/rtrace':>14s}")
    for name, (d, rt) in res.items():
        print(f"{name:16s} {d:14.2f} {rt:14.2f} {d / rt:14.2f}")
    for pat, base in (("mixfunc", "plain"), ("brightfunc sky", "glow sky")):
        print(f"{pat} / {base}: daylum {res[pat][0] / res[base][0]:.2f}x, "
              f"rtrace {res[pat][1] / res[base][1]:.2f}x")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 100_000)
