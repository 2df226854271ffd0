"""Horizontal illuminance of skies: closed forms, numerical integrals, and through the tracer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from daylum.sky import luminance as lum
from daylum.sky.gendaylit import compute_gendaylit, parse_gendaylit
from daylum.sky.gensky import compute_gensky, parse_gensky
from daylum.sky.make import GLOWS

from .helpers import scene_args


def _lattice(n=20000):
    """Equal-area Fibonacci points on the upper hemisphere (directions, weight 2*pi/n each)."""
    k = np.arange(n) + 0.5
    z = k / n
    phi = k * math.pi * (3 - math.sqrt(5))
    s = np.sqrt(1 - z * z)
    return np.stack([s * np.cos(phi), s * np.sin(phi), z], 1)


def test_quadrature_closed_forms():
    """int cos d_omega = pi; Moon & Spencer (1 + 2 cos)/3 gives exactly E = 7 pi Lz / 9."""
    assert lum.horizontal_irradiance(lambda a, d: np.ones(len(d)), ()) == pytest.approx(
        math.pi, rel=1e-13)
    lz = 12.5
    assert lum.horizontal_irradiance(lum.overcast_df, (lz, 3.0)) == pytest.approx(
        7 * math.pi * lz / 9, rel=1e-12)


def test_uniform_skies_give_pi_l():
    """E = pi L: gensky's uniform sky with ground = sky (-g 1), and CIE standard sky 5."""
    sky = compute_gensky(parse_gensky("-ang 30 0 -u -b 7 -g 1".split()))
    assert sky.ground == pytest.approx(sky.zenith)
    e = lum.horizontal_irradiance(lum.skybright, (3, sky.zenith, sky.ground))
    assert e == pytest.approx(math.pi * 7, rel=1e-12)
    from daylum.sky.cie import make_cie_sky

    cie = make_cie_sky(5, (0.0, -0.5, math.sqrt(0.75)), zenith=4.0)
    assert cie.diffuse_horizontal == pytest.approx(4.0 * math.pi, rel=1e-10)


@pytest.mark.parametrize("args,tol", [
    ("-ang 45 0 -u -B 100", 0.005), ("-ang 45 0 -c -B 100", 0.003),
    ("-ang 20 0 -s -B 100", 0.01), ("-ang 60 0 -s -B 100", 0.005),
    ("-ang 30 0 -i -B 100", 0.005), ("-ang 70 0 -i -B 100", 0.02),
])
def test_gensky_B_gives_about_B(args, tol):
    """gensky's -B is met only approximately: the horizon blend with the ground and, for the
    clear and intermediate skies, its polynomial fit of the normalisation (docs/sky.md)."""
    sky = compute_gensky(parse_gensky(args.split()))
    e = lum.horizontal_irradiance(lum.skybright, (sky.options.skytype, sky.zenith, sky.ground,
                                                  sky.f2, *sky.direction))
    assert abs(e / 100 - 1) < tol


@pytest.mark.radiance
@pytest.mark.parametrize("args", ["-ang 45 0 -c", "-ang 30 20 +s", "-ang 15 -60 +i -g 0.4",
                                  "6 21 9 -a 52 -o 0 -m 0 -u"])
def test_horizontal_lux_is_exact(radiance, rcalc_sky, args):
    """``daylum sky ... --horizontal-lux E``: Radiance's own skybright.cal, evaluated by real
    rcalc on daylum's printed arguments and summed over 20000 equal-area directions, gives E."""
    from types import SimpleNamespace

    from daylum.sky.make import gensky_sky
    from tests.support.radiance_ref import radiance_dirs

    ns = SimpleNamespace(horizontal_lux=12000.0, zenith_luminance=None, sun=None)
    text, _ = gensky_sky(ns, args.split())
    fn, _, a = scene_args(text)
    d = _lattice()
    vals = rcalc_sky(radiance_dirs()[1] / "skybright.cal", fn, a, d)
    e = float(np.sum(vals * d[:, 2]) * 2 * math.pi / len(d))
    assert e * 179 == pytest.approx(12000.0, rel=2e-3)


@pytest.mark.radiance
@pytest.mark.parametrize("args", ["6 21 12 -W 800 100", "-ang 40 20 -W 600 150",
                                  "1 1 12 -W 0 200", "-ang 30 0 -P 2.2 0.25"])
def test_perez_exact_and_gendaylit_error(radiance, rcalc_sky, args):
    """gendaylit normalises with a 145-point sum that leaves the sky 1-2 % below the diffuse
    value asked for; ``--exact`` rescales it so Radiance's perezlum.cal integrates to it."""
    from types import SimpleNamespace

    from daylum.sky.make import perez_sky
    from tests.support.radiance_ref import radiance_dirs

    sky = compute_gendaylit(parse_gendaylit(args.split()))
    d = _lattice()
    cal = radiance_dirs()[1] / "perezlum.cal"
    fn, _, a = scene_args(radiance("gendaylit", *args.split()))
    raw = float(np.sum(rcalc_sky(cal, fn, a, d) * d[:, 2]) * 2 * math.pi / len(d))
    assert 0.97 < raw / sky.target_diffuse < 1.0
    ns = SimpleNamespace(horizontal_lux=None, zenith_luminance=None, sun=None, exact=True)
    text, _ = perez_sky(ns, args.split())
    fn, _, a = scene_args(text)
    e = float(np.sum(rcalc_sky(cal, fn, a, d) * d[:, 2]) * 2 * math.pi / len(d))
    assert e == pytest.approx(sky.target_diffuse, rel=2e-3)


def _trace_up(text: str, tmp_path, samples=16384):
    """Irradiance on an upward sensor at the origin of a sky scene, via daylum's tracer."""
    trace = pytest.importorskip("daylum.drivers")
    import daylum.scene

    f = tmp_path / "sky.rad"
    f.write_text(text)
    res = trace.irradiance(daylum.scene.load(f), np.array([[0, 0, 0, 0, 0, 1.0]]),
                           samples=samples, seed=3, bounces=0)
    return float(res.rgb[0, 0]), float(res.rgb_stderr[0, 0])


@pytest.mark.slow
def test_tracer_gensky_overcast_sensor(tmp_path):
    """``!gensky -c`` through daylum's tracer: E = 7 pi Lz / 9 (Moon & Spencer) up to the
    horizon blend, which lowers it by 0.14 %; the traced value agrees with the exact
    integral of skybright.cal within 4 reported standard errors, and with 7 pi Lz/9 to 0.5 %."""
    text = "!gensky -ang 45 0 -c -B 100" + GLOWS
    sky = compute_gensky(parse_gensky("-ang 45 0 -c -B 100".split()))
    exact = lum.horizontal_irradiance(lum.skybright, (2, sky.zenith, sky.ground))
    e, se = _trace_up(text, tmp_path)
    assert se > 0
    assert abs(e - exact) < 4 * se
    assert abs(e - 7 * math.pi * sky.zenith / 9) < 4 * se
    assert e == pytest.approx(7 * math.pi * sky.zenith / 9, rel=5e-3)


@pytest.mark.slow
def test_tracer_uniform_and_df_skies(tmp_path):
    """Closed forms through the tracer: uniform gensky sky with -g 1 gives E = pi L; the
    daylight-factor sky gives E_out = 7 pi Lz / 9 (its reported outside illuminance)."""
    from daylum.sky import daylight_factor_sky

    e, se = _trace_up("!gensky -ang 30 0 -u -b 7 -g 1" + GLOWS, tmp_path)
    assert abs(e - math.pi * 7) < 4 * se + 1e-9
    df = daylight_factor_sky(10000.0, 0.2)
    e, se = _trace_up(df.text, tmp_path)
    assert abs(e - df.outside_irradiance) < 4 * se
    assert df.outside_irradiance == pytest.approx(7 * math.pi * df.zenith_radiance / 9)
