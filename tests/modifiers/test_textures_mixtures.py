"""texfunc, texdata, mixfunc, mixdata, mixpict and mixtures of patterns against real rtrace.

Each scene is a floor under a sun (a light on a source, deterministic in both tracers),
seen by rays looking straight down, so the radiance is rho/pi * E_sun * cos(sun, normal)
times the pattern; rtrace -ab 0 gives it exactly, daylum within its standard error
(mixtures of materials are chosen per path with probability coef, so they are noisy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.modifiers.helpers import SUN, close, daylum_radiance, down_rays, rtrace, write

FLOOR = "floor polygon fl 0 0 12 -1 -1 0  6 -1 0  6 4 0  -1 4 0\n"
FONT_FILE = Path(__file__).resolve().parents[2] / "daylum" / "lib" / "daylum.fnt"
PTS = [[0.3, 0.2], [1.1, 1.7], [2.5, 0.9], [3.7, 2.2], [4.5, 3.5], [5.5, 0.1], [0.9, 3.1]]


def _check(tmp_path, radiance, scene, files=None, samples=4, rel=0.005, vary=True):
    write(tmp_path, {"s.rad": SUN + scene, **(files or {})})
    rays = down_rays(PTS)
    ref = rtrace(radiance, tmp_path, "s.rad", rays)
    got, err = daylum_radiance(tmp_path, "s.rad", rays, samples=samples)
    assert np.all(close(got, ref, err, rel=rel)), (got, ref, err)
    if vary:  # the modifier really changes the answer from point to point
        assert np.ptp(ref, axis=0).max() > 0.05 * ref.mean(), ref
    return got, ref


def test_texfunc_perturbs_the_shading_normal(tmp_path, radiance):
    scene = """
void texfunc wave 6 xp yp 0 tex.cal -rz 30
0 1 0.4
wave plastic floor 0 0 5 .5 .5 .5 0 0
""" + FLOOR
    cal = "xp = A1 * sin(3*Px);\nyp = A1 * 0.5 * cos(2*Py);\n"
    _check(tmp_path, radiance, scene, {"tex.cal": cal})


def test_texdata_and_pattern_on_texture_chain(tmp_path, radiance):
    scene = """
void colorfunc tint 4 1 Py/4+.5 .8 .
0 0
tint texdata bump 8 fx fy fz tx.dat ty.dat tx.dat t.cal Px
0 0
bump plastic floor 0 0 5 .5 .5 .5 0 0
""" + FLOOR
    files = {"tx.dat": "1\n0 6 4\n0.3 -0.2 0.5 0.0\n", "ty.dat": "1\n0 6 3\n0 0.4 -0.3\n",
             "t.cal": "fx(a, b, c) = a;\nfy(a, b, c) = b;\nfz(a, b, c) = c * 0.5;\n"}
    _check(tmp_path, radiance, scene, files)


def test_mixfunc_of_materials(tmp_path, radiance):
    scene = """
void plastic red 0 0 5 .7 .1 .1 0 0
void plastic blue 0 0 5 .1 .1 .7 0 0
void mixfunc mix 4 red blue c mix.cal
0 0
mix polygon fl 0 0 12 -1 -1 0  6 -1 0  6 4 0  -1 4 0
"""
    _check(tmp_path, radiance, scene, {"mix.cal": "c = Px / 6;\n"}, samples=400, rel=0.0)


def test_mixture_of_patterns_mixdata_with_void(tmp_path, radiance):
    scene = """
void colorfunc warm 4 1 .6 .3 .
0 0
void mixdata mx 6 warm void f m.dat m.cal Py
0 0
mx plastic floor 0 0 5 .6 .6 .6 0 0
""" + FLOOR
    files = {"m.dat": "1\n-1 4 6\n0 .2 .9 .4 1 .3\n", "m.cal": "f(v) = v;\n"}
    _check(tmp_path, radiance, scene, files)


def test_mixture_uses_the_last_definition_of_a_name(tmp_path, radiance):
    """A name defined twice before the mixture: the later definition is the one used."""
    scene = """
void plastic a 0 0 5 .1 .1 .1 0 0
void plastic b 0 0 5 .1 .8 .4 0 0
void plastic a 0 0 5 .8 .4 .1 0 0
void mixfunc mix 4 a b Px/6 .
0 0
mix polygon fl 0 0 12 -1 -1 0  6 -1 0  6 4 0  -1 4 0
"""
    _check(tmp_path, radiance, scene, samples=400, rel=0.0)


@pytest.mark.xfail(strict=True, reason="scene loader binds mixture names to the last "
                   "definition in the whole scene; rtrace uses the last one before the mixture")
def test_mixture_ignores_redefinitions_after_it(tmp_path, radiance):
    scene = """
void plastic a 0 0 5 .1 .1 .1 0 0
void plastic b 0 0 5 .1 .8 .4 0 0
void mixfunc mix 4 a b Px/6 .
0 0
mix polygon fl 0 0 12 -1 -1 0  6 -1 0  6 4 0  -1 4 0
void plastic a 0 0 5 .8 .4 .1 0 0
"""
    _check(tmp_path, radiance, scene, samples=400, rel=0.0)


def test_shadow_rays_through_mixtures_with_void(tmp_path, radiance):
    """A screen that is plastic where coef = 1 and void where 0: the sun reaching sensors
    under it is E_sun cos (1 - coef) at the crossing point (rtrace -I -ab 0 blends too).
    A glass/void text sign above adds glyph-shaped shadows; the sun is made small (0.02 deg)
    so that rtrace's one ray to its centre and daylum's samples over its disc agree at the
    glyph edges."""
    scene = SUN.replace("0.5", "0.02").replace("1000 1000 1000", "6e5 6e5 6e5") + """
void plastic grey 0 0 5 .5 .5 .5 0 0
void mixfunc screen 4 grey void c s.cal
0 0
screen polygon sc 0 0 12 -5 -5 2  9 -5 2  9 9 2  -5 9 2
void glass gl 0 0 3 .8 .8 .8
void mixtext sign 5 gl void """ + str(FONT_FILE) + """ . XYZ
0
9 0 1.6 2.5  1 0 0  0 -1.2 0
sign polygon sg 0 0 12 -1 -1 2.5  6 -1 2.5  6 1.6 2.5  -1 1.6 2.5
"""
    write(tmp_path, {"s.rad": scene, "s.cal": "c = 0.5 + 0.45 * sin(3 * Px) * cos(2 * Py);\n"})
    xs, ys = np.meshgrid(np.linspace(0.1, 4.3, 7), np.linspace(-0.2, 1.5, 4))
    sensors = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size),
                               np.zeros((xs.size, 2)), np.ones(xs.size)])
    import daylum.drivers
    import daylum.scene
    sc = daylum.scene.load(tmp_path / "s.rad")
    res = daylum.drivers.irradiance(sc, sensors, samples=4, direct_only=True, seed=2, workers=1)
    ref = rtrace(radiance, tmp_path, "s.rad", sensors, irradiance=True) @ \
        np.array([0.265, 0.670, 0.065]) * 179
    assert np.ptp(ref) > 0.3 * ref.max()
    assert np.all(close(res.lux, ref, res.lux_stderr, rel=0.01)), (res.lux, ref)


def test_mixtures_and_textures_same_numbers_on_two_workers(tmp_path):
    """Per-lane mixture choices are keyed by path and segment, never by worker."""
    import daylum.drivers
    import daylum.scene
    scene = SUN + """
void plastic red 0 0 5 .7 .1 .1 0 0
void texfunc wave 4 .3*sin(4*Px) 0 0 .
0 0
wave plastic blue 0 0 5 .1 .1 .7 0 0
void mixfunc mix 4 red blue Px/6 .
0 0
mix polygon fl 0 0 12 -1 -1 0  6 -1 0  6 4 0  -1 4 0
mix polygon wall 0 0 12 -1 4 0  6 4 0  6 4 3  -1 4 3
"""
    write(tmp_path, {"s.rad": scene})
    sc = daylum.scene.load(tmp_path / "s.rad")
    xs = np.linspace(0, 5, 12)
    sensors = np.column_stack([xs, np.full(12, 1.0), np.full(12, 0.5), np.zeros(12),
                               np.zeros(12), np.ones(12)])
    kw = dict(samples=8, bounces=2, seed=9)
    a = daylum.drivers.irradiance(sc, sensors, workers=1, **kw)
    b = daylum.drivers.irradiance(sc, sensors, workers=2, **kw)
    assert np.array_equal(a.rgb, b.rgb)
    assert np.all(a.lux > 0)
