"""mist: extinction and single scattering in a participating medium, against closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from daylum.materials.mist import phase
from tests.trace.tracehelp import daylum_lux, rtrace_lux, write_scene

SUN = "void light solar 0 0 3 1e6 1e6 1e6\nsolar source sun 0 0 4 {} {} {} 0.5\n"
SUN_E = 1e6 * 2 * np.pi * (1 - np.cos(np.radians(0.25)))  # W/m^2 normal to the beam


def _slab(name, h, z0=1.0):
    return f"!genbox {name} slab 60 60 {h} | xform -t -30 -30 {z0}\n"


@pytest.mark.radiance
def test_sun_through_mist_slab(tmp_path, radiance):
    """Pure extinction (ext per metre, no albedo) in a slab of thickness h: the sun reaching
    a sensor below (outside the medium) is E = E_sun cos(i) exp(-ext h / cos(i)) per channel;
    rtrace -ab 0 agrees."""
    ext, h = np.array([0.3, 0.5, 0.8]), 0.7
    d = np.array([0.3, -0.4, 0.8])
    p = write_scene(tmp_path, SUN.format(*d) + f"void mist fog 0 0 3 {ext[0]} {ext[1]} "
                    f"{ext[2]}\n" + _slab("fog", h))
    pts = [[0, 0, 0, 0, 0, 1], [2, 1, 0.5, 0, 0, 1]]
    lux, _ = daylum_lux(p, pts, samples=16, target_error=0, direct_only=True)
    c = d[2] / np.linalg.norm(d)
    exp = 179 * SUN_E * c * np.exp(-ext * h / c) @ np.array([0.265, 0.670, 0.065])
    assert np.allclose(lux, exp, rtol=1e-4), (lux, exp)
    ref = rtrace_lux(radiance, p, pts, "-ab", "0")
    assert np.allclose(ref, exp, rtol=2e-3), (ref, exp)


def test_glow_seen_through_mist(tmp_path):
    """A camera ray crossing a mist slab of thickness h at incidence i towards a large glow:
    L = Le exp(-ext h / cos i); from inside the medium (the origin in the slab) only the part
    of the path inside counts."""
    import daylum.drivers
    import daylum.scene
    ext, h, le = 0.4, 2.0, 5.0
    p = write_scene(tmp_path, f"""
void glow wallglow 0 0 4 {le} {le} {le} 0
wallglow polygon wall 0 0 12 -50 -50 10  -50 50 10  50 50 10  50 -50 10
void mist fog 0 0 3 {ext} {ext} {ext}
""" + _slab("fog", h, 3.0))
    i = np.radians(30)
    org = np.array([[0, 0, 0.0], [0, 0, 4.0]])
    dirs = np.array([[np.sin(i), 0, np.cos(i)]] * 2)
    res = daylum.drivers.radiance(daylum.scene.load(p, allow_exec=True), org, dirs, samples=4,
                                workers=1)
    exp = le * np.exp(-ext * np.array([h, 1.0]) / np.cos(i))
    assert np.allclose(res.rgb[:, 0], exp, rtol=1e-4), (res.rgb, exp)  # ray offsets


@pytest.mark.parametrize("g", [0.0, 0.6])
def test_single_scattering_of_a_beam(tmp_path, g):
    """The sun (named by its source surface) falls straight down on a mist slab z in [0, H]
    (extinction s, albedo a, eccentricity g) over a black floor; a camera ray from above at
    angle i to the vertical sees the light scattered towards it:
    L = a s p(-cos i) E_sun (1 - exp(-s (H / cos i)(1 + cos i))) / (s (1 + cos i)),
    p the Henyey-Greenstein phase function (the light turns by 180 - i degrees)."""
    import daylum.drivers
    import daylum.scene
    s, a, H = 0.5, 0.8, 1.5
    p = write_scene(tmp_path, SUN.format(0, 0, 1) + f"""
void mist fog 1 sun 0 7 {s} {s} {s} {a} {a} {a} {g}
void plastic black 0 0 5 0 0 0 0 0
black polygon floor 0 0 12 -60 -60 -0.01  60 -60 -0.01  60 60 -0.01  -60 60 -0.01
""" + _slab("fog", H, 0.0))
    i = np.radians(35)
    org = np.array([[0, 0, H + 1.0]])
    dirs = np.array([[np.sin(i), 0, -np.cos(i)]])
    res = daylum.drivers.radiance(daylum.scene.load(p, allow_exec=True), org, dirs,
                                samples=4000, workers=1, seed=2)
    c = np.cos(i)
    exp = a * s * phase(g, np.array([-c]))[0] * SUN_E * \
        (1 - np.exp(-s * (H / c) * (1 + c))) / (s * (1 + c))
    got, err = res.rgb[0, 0], res.rgb_stderr[0, 0]
    assert abs(got - exp) < 4 * err + 2e-3 * exp, (got, err, exp)
    assert err < 0.02 * exp


def test_mist_names_surfaces_and_warns_on_unknown(tmp_path):
    """mist names its sources by surface identifier (a modifier name is not one): the scene
    loads; check warns about a name that is no surface, as rtrace does."""
    from daylum.scene import load

    p = write_scene(tmp_path, """
void light lamp 0 0 3 100 100 100
lamp sphere bulb 0 0 4 0 0 3 0.1
void mist fog 2 bulb lamp 0 3 .05 .9 0
fog sphere vol 0 0 4 0 0 1 5
""")
    sc = load(p)
    notes = [str(w) for w in sc.warnings if "mist" in str(w)]
    assert len(notes) == 1 and "'lamp'" in notes[0] and ":4:" in notes[0], notes


LAMP_FOG = """void light lamp 0 0 3 100 100 100
lamp sphere bulb 0 0 4 0 0 3 0.1
void mist fog 1 bulb 0 {}
fog sphere vol 0 0 4 0 0 3 2
"""


@pytest.mark.radiance
@pytest.mark.parametrize("rargs,as_rargs", [
    ("0", ""), ("1 .1", ""), ("2 .1 .1", ""),
    ("4 .1 .2 .3 .5", "3 .1 .2 .3"), ("5 .1 .2 .3 .5 .5", "3 .1 .2 .3")])
def test_mist_takes_0_to_7_real_arguments_as_radiance(tmp_path, radiance, rargs, as_rargs):
    """Radiance's mist takes 0 to 7 real arguments: the extinction when there are 3 or more,
    the albedo when 6 or more, g the seventh; an incomplete group is unset. A lamp inside a
    sphere of fog lights a sensor outside it: with fewer than 3 arguments the fog is inert
    (as no fog at all), with 4 or 5 it is the 3-argument fog; daylum and rtrace -ab 0 agree
    for each (within 1 %: daylum averages the attenuation over the lamp's visible surface)."""
    pts = [[0, 0, 0, 0, 0, 1], [1, 0.5, 0, 0, 0, 1]]
    got = write_scene(tmp_path, LAMP_FOG.format(rargs), "got.rad")
    same = write_scene(tmp_path, LAMP_FOG.format(as_rargs) if as_rargs else
                       LAMP_FOG.split("void mist")[0], "same.rad")
    lux, _ = daylum_lux(got, pts, samples=16, target_error=0, direct_only=True)
    lux_same, _ = daylum_lux(same, pts, samples=16, target_error=0, direct_only=True)
    assert np.allclose(lux, lux_same, rtol=1e-9), (lux, lux_same)
    ref = rtrace_lux(radiance, got, pts, "-ab", "0")
    ref_same = rtrace_lux(radiance, same, pts, "-ab", "0")
    assert np.allclose(ref, ref_same, rtol=1e-6), (ref, ref_same)
    assert np.allclose(lux, ref, rtol=0.01), (lux, ref)
    if not as_rargs:  # and nothing is scattered towards a camera ray inside the fog
        import daylum.drivers
        import daylum.scene
        res = daylum.drivers.radiance(daylum.scene.load(got), np.array([[1.0, 0, 2]]),
                                    np.array([[0, 1.0, 0]]), samples=16, workers=1)
        assert np.all(res.rgb == 0), res.rgb


def test_mist_with_more_than_7_real_arguments_is_refused(tmp_path):
    from daylum.errors import SceneError
    from daylum.scene import load

    p = write_scene(tmp_path, LAMP_FOG.format("8 .1 .1 .1 .5 .5 .5 0 1"))
    with pytest.raises(SceneError, match=r"mist 'fog' needs 0 to 7 real arguments, got 8") as e:
        load(p)
    assert e.value.line == 3


def test_nested_mist_is_a_located_error(tmp_path, capsys):
    """A mist with its own extinction inside another (Radiance adds the extinctions) is not
    modelled: grid stops with one line naming the inner mist's file and line, exit 2, and
    writes no results."""
    from daylum.cli import main

    p = write_scene(tmp_path, LAMP_FOG.format("3 .05 .05 .05") + """
void mist thick_fog 1 bulb 0 3 .2 .2 .2
thick_fog sphere inner 0 0 4 0 0 2.5 1
""")
    pts = tmp_path / "s.pts"
    pts.write_text("0 0 2.5 1 0 0\n0 0 0.5 0 0 1\n")
    out = tmp_path / "out.txt"
    rc = main(["grid", str(p), "--points", str(pts), "-o", str(out), "--samples", "16"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2
    assert len(err) == 1 and err[0].startswith(f"{p}:6: mist 'thick_fog' lies inside"), err
    assert "mist 'fog'" in err[0]
    assert not out.exists()


@pytest.mark.radiance
def test_source_only_mist_inside_another_adds_its_sources(tmp_path, radiance):
    """Radiance's light-beam cones: a mist with no real arguments inside a fog adds its named
    sources to the fog, which scatters them with its own extinction s, albedo a and g (0)
    only along the part of a ray inside the inner volume. A horizontal camera ray at z = 1
    crosses an inner sphere (centre (0, 0, 1), radius 0.5) 2 m below a lamp (radiance Le,
    radius R) in a fog sphere of radius 5 (centre the lamp) that names nothing:
    L = int exp(-s (x - x0)) a s / (4 pi) Le Omega(r) exp(-s (r - R)) dx over the inner
    sphere, Omega(r) = 2 pi (1 - sqrt(1 - R^2 / r^2)), r the distance to the lamp's centre,
    x0 where the ray enters the fog (or starts: a ray from the inner sphere's centre).
    rtrace -ab 0 agrees with the same integral without exp(-s (r - R)): its shadow rays
    from inside a mist are not attenuated (see test above). Without the inner sphere the fog
    scatters nothing; a sensor outside the fog that does not see the inner sphere sees the
    lamp attenuated by the fog alone."""
    import daylum.drivers
    import daylum.scene
    s_, a, le, R = 0.05, 0.9, 100.0, 0.1
    fog = f"""void light lamp 0 0 3 {le} {le} {le}
lamp sphere bulb 0 0 4 0 0 3 {R}
void mist fog 0 0 6 {s_} {s_} {s_} {a} {a} {a}
fog sphere vol 0 0 4 0 0 3 5
"""
    cone = "void mist beam 1 bulb 0 0\nbeam sphere cone 0 0 4 0 0 1 0.5\n"

    def quad(x_lo, x0, shadow=True):
        x = np.linspace(x_lo, 0.5, 4001)
        r = np.sqrt(x ** 2 + 4.0)
        f = np.exp(-s_ * (x - x0)) * a * s_ / (4 * np.pi) * le * 2 * np.pi * \
            (1 - np.sqrt(1 - R ** 2 / r ** 2)) * np.exp(-s_ * (r - R) * shadow)
        return float(np.sum((f[1:] + f[:-1]) / 2 * np.diff(x)))

    x_in = -np.sqrt(21.0)
    exp = np.array([quad(-0.5, x_in), quad(0.0, 0.0)])
    org, dirs = np.array([[-6.0, 0, 1], [0, 0, 1]]), np.array([[1.0, 0, 0]] * 2)
    p = write_scene(tmp_path, fog + cone, "nested.rad")
    res = daylum.drivers.radiance(daylum.scene.load(p), org, dirs, samples=2000, workers=1,
                                seed=4)
    got, err = res.rgb[:, 0], res.rgb_stderr[:, 0]
    assert np.all(np.abs(got - exp) < 4 * err + 0.02 * exp), (got, err, exp)
    assert np.all(err < 0.03 * exp), (err, exp)
    octree = p.with_suffix(".oct")
    octree.write_bytes(radiance("oconv", p.name, cwd=tmp_path, text=False))
    out = radiance("rtrace", "-h", "-u+", "-ab", "0", "-ms", "0.01", octree.name,
                   input="-6 0 1 1 0 0\n" * 8, cwd=tmp_path)
    ref = np.loadtxt(out.splitlines(), ndmin=2)[:, 0].mean()
    assert abs(ref / quad(-0.5, x_in, shadow=False) - 1) < 0.02, (ref, exp)
    alone = daylum.drivers.radiance(daylum.scene.load(write_scene(tmp_path, fog, "fog.rad")),
                                  org, dirs, samples=64, workers=1)
    assert np.all(alone.rgb == 0), alone.rgb
    # outside the fog, seeing the lamp but not the inner sphere (10 degrees below their
    # horizon): the light of the cone's in-scattering does not reach them
    pts = [[0, 6, 5, 0, -0.4, 0.9165], [6, 0, 5, -0.4, 0, 0.9165]]
    lux, _ = daylum_lux(p, pts, samples=16, target_error=0, direct_only=True)
    lux_fog, _ = daylum_lux(write_scene(tmp_path, fog, "fog.rad"), pts, samples=16,
                            target_error=0, direct_only=True)
    assert np.all(lux > 0) and np.allclose(lux, lux_fog, rtol=1e-9), (lux, lux_fog)
