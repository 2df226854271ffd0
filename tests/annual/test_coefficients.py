"""Daylight coefficients and the exact sun of ``daylum annual`` (daylum.annual.trace).

A 4 x 4 x 3 m room with a 2 x 1 m south window, a handful of hours of a made-up weather
record at Seville's position: each hour must agree with ``daylum grid`` under that hour's
own gendaylit sky within the two runs' standard errors, the sun's disc through an opening
must give the closed form, and bad scenes and grids must fail clearly.
"""

from __future__ import annotations

import math
import types

import numpy as np
import pytest

import daylum.drivers
import daylum.scene
from daylum.annual.sky import SUN_OMEGA, hour_sky, hour_sky_text, hourly_skies, perez_radiance
from daylum.annual.trace import annual_trace, prepare
from daylum.errors import SceneError, UsageError
from daylum.sky.luminance import perezlum
from daylum.trace.basis import SkyBins

WINDOW = ((1, 0, 1), (1, 0, 2), (3, 0, 2), (3, 0, 1))


def _poly(mat, name, pts):
    return (f"{mat} polygon {name}\n0\n0\n{3 * len(pts)} "
            + " ".join(f"{x:g} {y:g} {z:g}" for x, y, z in pts) + "\n")


def room(window: str | None = "glass") -> str:
    """The room; window "glass", "open" (a hole) or None (wall)."""
    t = ("void plastic wall 0 0 5 .5 .5 .5 0 0\nvoid plastic floor 0 0 5 .2 .2 .2 0 0\n"
         "void plastic ceil 0 0 5 .8 .8 .8 0 0\nvoid glass pane 0 0 3 .96 .96 .96\n")
    t += _poly("floor", "fl", [(0, 0, 0), (4, 0, 0), (4, 4, 0), (0, 4, 0)])
    t += _poly("ceil", "cl", [(0, 0, 3), (0, 4, 3), (4, 4, 3), (4, 0, 3)])
    t += _poly("wall", "w", [(0, 0, 0), (0, 4, 0), (0, 4, 3), (0, 0, 3)])
    t += _poly("wall", "e", [(4, 0, 0), (4, 0, 3), (4, 4, 3), (4, 4, 0)])
    t += _poly("wall", "n", [(0, 4, 0), (4, 4, 0), (4, 4, 3), (0, 4, 3)])
    t += _poly("wall", "s1", [(0, 0, 0), (0, 0, 1), (4, 0, 1), (4, 0, 0)])
    t += _poly("wall", "s2", [(0, 0, 2), (0, 0, 3), (4, 0, 3), (4, 0, 2)])
    t += _poly("wall", "s3", [(0, 0, 1), (0, 0, 2), (1, 0, 2), (1, 0, 1)])
    t += _poly("wall", "s4", [(3, 0, 1), (3, 0, 2), (4, 0, 2), (4, 0, 1)])
    if window == "glass":
        t += _poly("pane", "win", WINDOW)
    elif window is None:
        t += _poly("wall", "win", WINDOW)
    return t


def weather(rows):
    """An AnnualWeather-like record of (month, day, mid-hour, DNI, DHI) rows, Seville."""
    a = np.array(rows, float)
    return types.SimpleNamespace(
        path="test.epw", place="Seville", latitude=37.42, longitude=5.9, meridian=-15.0,
        elevation=0.0, month=a[:, 0].astype(int), day=a[:, 1].astype(int), hour=a[:, 2],
        dni=a[:, 3], dhi=a[:, 4], line=np.arange(len(a)) + 9)


# a sunny summer noon, an overcast winter noon, a low morning sun, a night
HOURS = [(6, 21, 12.5, 800, 100), (12, 21, 12.5, 0, 150), (3, 21, 8.5, 300, 80),
         (6, 21, 0.5, 0, 0)]
SENSORS = np.array([[2, 1, 0.8, 0, 0, 1], [2, 2, 0.8, 0, 0, 1], [2, 3, 0.8, 0, 0, 1],
                    [1, 0.5, 1.5, 0, 1, 0]], float)


def test_hours_agree_with_grid_under_each_hours_sky():
    w = weather(HOURS)
    scene, warns = prepare(daylum.scene.load_text(room(), "room.rad"))
    assert warns == []
    res = annual_trace(scene, SENSORS, w, samples=512, target_error=0, workers=1)
    assert res.illuminance.shape == (4, 4) and res.illuminance.dtype == np.float32
    assert np.all(res.illuminance[3] == 0) and np.all(res.direct_sun[3] == 0)
    for h in range(3):
        sc = daylum.scene.load_text(room() + hour_sky_text(w, h), "room.rad")
        ref = daylum.drivers.irradiance(sc, SENSORS, samples=1024, target_error=0, workers=1,
                                      cache="off")
        a, se = res.illuminance[h], res.stderr[h]
        assert np.all(se > 0)
        tol = 4 * np.sqrt(se**2 + ref.lux_stderr**2) + 0.01 * ref.lux
        assert np.all(np.abs(a - ref.lux) <= tol), (h, a, ref.lux, tol)


def _in_sun(w, h):
    """A point 0.8 m above the floor lit by the sun through the window's centre."""
    s = np.array(hour_sky(w, h).direction)
    c = np.array([2.0, 0.0, 1.5])
    return c - s * (0.7 / s[2]), s


@pytest.mark.parametrize("window", ["open", "glass"])
def test_direct_sun_is_the_closed_form(window):
    """direct_sun = E_dn cos(incidence) T: E_dn = 179 L_sun Omega_sun (daylum's lux of the
    disc's radiance L_sun, gendaylit -W's), T the glass's transmittance at that angle."""
    from daylum.materials import glass

    w = weather([(12, 21, 12.5, 700, 60), (3, 21, 10.5, 500, 90)])
    scene, _ = prepare(daylum.scene.load_text(room(window), "room.rad"))
    for h in range(2):
        p, s = _in_sun(w, h)
        n = np.array([0.0, 0.0, 1.0])
        tilted = np.array([0.0, -0.6, 0.8])
        sens = np.array([[*p, *n], [*p, *tilted]])
        res = annual_trace(scene, sens, w, samples=8, target_error=0, workers=1)
        sky = hour_sky(w, h)
        e_dn = 179.0 * sky.solar * SUN_OMEGA
        T = 1.0
        if window == "glass":
            t, _ = glass.coefficients(np.array([[0.96] * 3]), np.array([1.52]),
                                      np.array([-s[1]]))
            T = float(t[0] @ np.array([0.265, 0.670, 0.065]))
        want = e_dn * T * np.array([s @ n, s @ tilted])
        assert res.direct_sun[h] == pytest.approx(want, rel=1e-5)
        assert np.all(res.illuminance[h] > res.direct_sun[h])


@pytest.mark.radiance
def test_sun_illuminance_is_real_gendaylits(radiance):
    """The disc's direct-normal illuminance is 179 x gendaylit's printed solar radiance x the
    disc's solid angle, at gendaylit's printed direction."""
    w = weather([(6, 21, 9.5, 650, 120)])
    txt = radiance("gendaylit", "6", "21", "9.5", "-W", "650", "120", "-a", "37.42",
                   "-o", "5.9", "-m", "-15", "-g", "0.2")
    words = " ".join(x for x in txt.splitlines() if not x.startswith("#")).split()
    i = words.index("solar")
    L = float(words[i + 4])  # void light solar 0 0 3 L L L
    j = words.index("sun")
    d = np.array([float(x) for x in words[j + 4:j + 7]])  # solar source sun 0 0 4 dx dy dz
    sk = hourly_skies(w, SkyBins(1))
    assert sk.sun_lux[0] == pytest.approx(179 * L * 2 * math.pi *
                                          (1 - math.cos(math.radians(0.2665))), rel=2e-3)
    assert sk.sun_dir[0] == pytest.approx(d, abs=2e-6)


def test_no_opening_gives_zeros_and_a_warning():
    scene, _ = prepare(daylum.scene.load_text(room(None), "room.rad"))
    res = annual_trace(scene, SENSORS[:2], weather(HOURS[:2]), samples=16, target_error=0,
                       workers=1)
    assert not np.any(res.illuminance) and not np.any(res.direct_sun)
    assert any("no opening" in m for m in res.warnings)


def test_scene_sky_is_an_error_or_ignored():
    text = room() + "void glow g 0 0 4 1 1 1 0\ng source sky 0 0 4 0 0 1 180\n"
    sc = daylum.scene.load_text(text, "room.rad")
    with pytest.raises(SceneError, match="own sky"):
        prepare(sc)
    scene, warns = prepare(sc, ignore_scene_sky=True)
    assert any("ignored" in m for m in warns)
    assert sum(s.prim.type == "source" for s in scene.surfaces) == 1  # the basis sky only


def test_grid_without_sensor_is_an_error():
    scene, _ = prepare(daylum.scene.load_text(room(), "room.rad"))
    with pytest.raises(UsageError, match="no sensor"):
        annual_trace(scene, np.zeros((0, 6)), weather(HOURS[:1]), workers=1)


@pytest.mark.parametrize("mf", [1, 2, 4])
def test_bins_cover_the_sphere(mf):
    b = SkyBins(mf)
    assert b.nsky == 144 * mf * mf + 1
    assert b.omega.sum() == pytest.approx(4 * math.pi)
    sub = b.subsamples(3)
    assert np.array_equal(b.index(sub), np.repeat(np.arange(b.n), 9))
    assert np.all(b.parents(1) < SkyBins(1).n)


def test_hourly_sky_is_perezlum_of_the_hour():
    w = weather(HOURS[:3])
    for h in range(3):
        s = hour_sky(w, h)
        args = np.array([[s.diffuse_norm, s.ground, *s.coef, *s.direction]])
        d = SkyBins(1).subsamples(2)
        assert perez_radiance(args, d)[:, 0] == pytest.approx(perezlum(args[0], d), rel=1e-12)


BLIND = ("void trans blind_mat 0 0 7 .6 .6 .6 0 0 .3 0\n"
         + _poly("blind_mat", "blind", [(1, 0.05, 1), (3, 0.05, 1), (3, 0.05, 2), (1, 0.05, 2)]))


def test_blinds_follow_the_lm83_rule():
    """An hour with more than 2 % of the sensors above 1,000 lx of direct sun uses the scene
    with blinds (its own coefficients and sun rays); direct_sun stays the open scene's."""
    w = weather([(12, 21, 12.5, 700, 60), (12, 21, 12.5, 0, 150), (6, 21, 0.5, 0, 0)])
    p, _ = _in_sun(w, 0)
    sens = np.array([[*p, 0, 0, 1], [2, 3.5, 0.8, 0, 0, 1]])
    open_, _ = prepare(daylum.scene.load_text(room(), "room.rad"))
    shut, _ = prepare(daylum.scene.load_text(room() + BLIND, "room.rad"))
    kw = dict(samples=64, target_error=0, workers=1)
    res = annual_trace(open_, sens, w, shade=shut, **kw)
    a = annual_trace(open_, sens, w, **kw)
    b = annual_trace(shut, sens, w, **kw)
    assert res.shaded.tolist() == [True, False, False]
    assert res.direct_sun[0, 0] > 1000 and np.array_equal(res.direct_sun, a.direct_sun)
    assert res.illuminance[0] == pytest.approx(b.illuminance[0], rel=1e-5)
    assert res.illuminance[1] == pytest.approx(a.illuminance[1], rel=1e-5)
    assert b.illuminance[0, 0] < a.illuminance[0, 0] / 2
    # a stricter rule (more than half the sensors) draws no blind
    res2 = annual_trace(open_, sens, w, shade=shut, shade_fraction=0.5, **kw)
    assert not res2.shaded.any()


def test_lamps_and_illums_are_named_in_warnings():
    text = room() + ("void light lamp 0 0 3 10 10 10\nlamp sphere bulb 0 0 4 2 2 2.5 0.1\n"
                     "void illum ill 1 pane 0 3 1 1 1\n"
                     "ill polygon iw 0 0 12 1 4 1 3 4 1 3 4 2 1 4 2\n")
    _, warns = prepare(daylum.scene.load_text(text, "room.rad"))
    assert any("'bulb'" in w and "daylight only" in w for w in warns)
    assert any("'iw'" in w and "illum" in w for w in warns)
    assert all(w.startswith("room.rad:") for w in warns)
