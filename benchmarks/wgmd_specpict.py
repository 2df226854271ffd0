"""Cost per ray of WGMDfunc and specpict: daylum against real rtrace, in the same run.

Scenes, each traced with N camera rays (default 50,000) down at a floor lit by a sun,
direct light only (-ab 0):

1. plastic: a glossy plastic floor (the baseline);
2. WGMDfunc: the same reflectances as a WGMDfunc with constant expressions;
3. WGMDfunc aniso: orientation and roughness from expressions of the hit point;
4. specpict: the plastic floor coloured by a 24-band hyperspectral picture.

Printed: microseconds per ray for daylum and rtrace and the ratios to the plastic floor.
Times are the best of 3 runs (daylum: one process, after a warm-up call that compiles).
Run: python benchmarks/wgmd_specpict.py [N]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from ray_timing import time_daylum, time_rtrace  # noqa: E402

WORK = Path(__file__).parent / "_work" / "wgmd_specpict"
SUN = "void light solar 0 0 3 1000 1000 1000\nsolar source sun 0 0 4 0.3 0.2 1 0.5\n"
FLOOR = "polygon fl 0 0 12 -50 -50 0  50 -50 0  50 50 0  -50 50 0\n"
SCENES = {
    "plastic": SUN + "void plastic m 0 0 5 .5 .5 .5 .05 .1\nm " + FLOOR,
    "WGMDfunc": SUN + "void WGMDfunc m 13 void .05 .1 .1 void 0 0 0 void 1 0 0 . 0 9 "
                      ".475 .475 .475 .475 .475 .475 0 0 0\nm " + FLOOR,
    "WGMDfunc aniso": SUN + "void WGMDfunc m 13 void .05 'rough(.08)' .15 void 0 0 0 void "
                            "'cos(ang)' 'sin(ang)' 0 w.cal 0 9 .475 .475 .475 .475 .475 .475 "
                            "0 0 0\nm " + FLOOR,
    "specpict": SUN + "void specpict sp 7 sf p.hsr w.cal Px Py -s 40 0 0\n"
                      "sp plastic m 0 0 5 .5 .5 .5 .05 .1\nm " + FLOOR,
}
CAL = "ang = atan2(Py, Px);\nrough(x) = x * (1 + .01 * abs(Px));\nsf(v, w) = v;\n"


def picture() -> bytes:
    from daylum.modifiers.specpict import encode_spectral_picture

    yy, xx = np.mgrid[0:64, 0:64] / 63.0
    k = np.arange(24) / 23.0
    vals = 0.2 + 0.6 * xx[..., None] * k + 0.2 * yy[..., None] * (1 - k)
    return encode_spectral_picture(vals, (780, 588, 480, 380))


def rays(n: int) -> np.ndarray:
    rng = np.random.default_rng(1)
    xy = rng.uniform(-20, 20, (n, 2))
    d = np.column_stack([rng.uniform(-.4, .4, (n, 2)), -np.ones(n)])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return np.column_stack([xy, np.full(n, 5.0), d])


def main(n: int) -> None:
    WORK.mkdir(parents=True, exist_ok=True)
    (WORK / "w.cal").write_text(CAL)
    (WORK / "p.hsr").write_bytes(picture())
    for name, text in SCENES.items():
        (WORK / f"{name.replace(' ', '_')}.rad").write_text(text)
    r = rays(n)
    res = {name: (time_daylum(WORK, name, r) / n * 1e6, time_rtrace(WORK, name, r) / n * 1e6)
           for name in SCENES}
    print(f"{n} rays per scene, direct light only, best of 3")
    print(f"{'scene':16s} {'daylum us/ray':>14s} {'rtrace us/ray':>14s} {'daylum/rtrace':>14s}")
    for name, (d, rt) in res.items():
        print(f"{name:16s} {d:14.2f} {rt:14.2f} {d / rt:14.2f}")
    base = res["plastic"]
    for name in list(SCENES)[1:]:
        print(f"{name} / plastic: daylum {res[name][0] / base[0]:.2f}x, "
              f"rtrace {res[name][1] / base[1]:.2f}x")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 50_000)
