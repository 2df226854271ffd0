"""Light sources through dielectric faces: refracted shadow rays (as rtrace's), MIS, caustics."""

from __future__ import annotations

import numpy as np
import pytest

from daylum.materials.dielectric import fresnel
from tests.trace.tracehelp import daylum_lux, rtrace_lux, write_scene

SUN = "void light solar 0 0 3 1e6 1e6 1e6\nsolar source sun 0 0 4 {} {} {} 0.5\n"
PANE = """void dielectric clear 0 0 5 .98 .98 .98 1.5 0
clear polygon top 0 0 12  -2 -2 1.05  2 -2 1.05  2 2 1.05  -2 2 1.05
clear polygon bot 0 0 12  -2 -2 0.95  -2 2 0.95  2 2 0.95  2 -2 0.95
void plastic floor 0 0 5 .5 .5 .5 0 0
floor polygon f 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0
"""
PTS = [[0, 0, 0.01, 0, 0, 1], [0.3, -0.2, 0.01, 0, 0, 1]]


def _slab_transmission(cosi, n, col, t):
    """Single pass through a parallel slab: Fresnel (unpolarised) at both faces times the
    absorption col^(path length inside), path length t / cos(refracted)."""
    cosi = np.atleast_1d(np.asarray(cosi, float))
    R1, ct = fresnel(cosi, np.full_like(cosi, 1 / n))
    R2, _ = fresnel(ct, np.full_like(cosi, n))
    return (1 - R1) * (1 - R2) * col ** (t / ct), R1, ct


def test_sun_through_parallel_slab_closed_form(tmp_path):
    """Sun (radiance L, half angle a, axis at cos c to the normal) through a slab of index n,
    thickness t, colour k per metre: E = L pi sin^2(a) c (1-R1)(1-R2) k^(t/cos_t); the
    shadow rays refract twice and leave parallel to where they came from."""
    n, k, t = 1.6, 0.7, 0.3
    d = np.array([0.4, -0.3, 0.85])
    p = write_scene(tmp_path, SUN.format(*d) + f"""
void dielectric slab 0 0 5 {k} {k} {k} {n} 0
!genbox slab box 40 40 {t} | xform -t -20 -20 1
""")
    lux, err = daylum_lux(p, PTS, samples=64, target_error=0, direct_only=True)
    c = d[2] / np.linalg.norm(d)
    T, _, _ = _slab_transmission(c, n, k, t)
    a = np.radians(0.25)
    exp = 179 * 1e6 * np.pi * np.sin(a) ** 2 * c * T[0]
    assert np.allclose(lux, exp, rtol=2e-4), (lux, exp)


def test_slab_displaces_the_beam_without_turning_it(tmp_path):
    """A small opaque square above a 0.6 m slab (n 1.5) casts its sun shadow shifted along the
    floor by t (tan i - tan r) towards the block (the slab's lateral displacement), not where
    the straight line would put it: a sensor in the straight shadow is lit, one in the
    displaced shadow dark."""
    n, t, i = 1.5, 0.6, np.radians(45)
    p = write_scene(tmp_path, SUN.format(np.sin(i), 0, np.cos(i)) + f"""
void dielectric slab 0 0 5 1 1 1 {n} 0
!genbox slab box 40 40 {t} | xform -t -20 -20 1
void plastic black 0 0 5 0 0 0 0 0
black polygon block 0 0 12 -0.1 -0.1 3  0.1 -0.1 3  0.1 0.1 3  -0.1 0.1 3
""")
    r = np.arcsin(np.sin(i) / n)
    shift = t * (np.tan(i) - np.tan(r))
    straight = -3.0 * np.tan(i)        # where the straight line from the block meets z = 0
    displaced = straight + shift       # the refracted beam is shifted back towards the block
    half = 0.1
    assert shift > 2 * half  # the two shadows do not overlap
    pts = [[straight, 0, 0, 0, 0, 1], [displaced, 0, 0, 0, 0, 1]]
    lux, _ = daylum_lux(p, pts, samples=16, target_error=0, direct_only=True)
    T, _, _ = _slab_transmission(np.cos(i), n, 1.0, t)
    full = 179 * 1e6 * np.pi * np.sin(np.radians(0.25)) ** 2 * np.cos(i) * T[0]
    assert lux[0] == pytest.approx(full, rel=1e-3)
    assert lux[1] == 0.0


@pytest.mark.parametrize("source", ["sky", "light"])
def test_uniform_source_through_slab_counts_once(tmp_path, source):
    """A uniform source of radiance L over the whole upper hemisphere (a glow sky, or a light
    polygon much larger than its height) seen through a slab: E = 2 pi L int T(i) cos sin di,
    with T the slab's transmission including its internal reflections,
    (1-R)^2 a / (1 - R^2 a^2), a = k^(t/cos_t). Light sampling (refracted shadow rays) and
    scattered paths both find this source often: counted twice or not at all by either, the
    value would be off by tens of per cent."""
    n, k, t = 1.5, 0.8, 0.3
    src = ("void glow g 0 0 4 1 1 1 0\ng source s 0 0 4 0 0 1 180\n" if source == "sky" else
           "void light g 0 0 3 1 1 1\n"
           "g polygon big 0 0 12 -1000 -1000 10 -1000 1000 10 1000 1000 10 1000 -1000 10\n")
    p = write_scene(tmp_path, src + f"""
void dielectric d 0 0 5 {k} {k} {k} {n} 0
!genbox d slab 4000 4000 {t} | xform -t -2000 -2000 1
""")
    lux, err = daylum_lux(p, [[0, 0, 0, 0, 0, 1]], samples=12000, target_error=0, bounces=0)
    m = 200000
    th = (np.arange(m) + 0.5) * (np.pi / 2 / m)
    _, R, ct = _slab_transmission(np.cos(th), n, k, t)
    a = k ** (t / ct)
    T = (1 - R) ** 2 * a / (1 - R * R * a * a)
    exp = 179 * 2 * np.pi * np.sum(T * np.cos(th) * np.sin(th)) * (np.pi / 2 / m)
    assert abs(lux[0] - exp) < 4 * err[0] + 1e-3 * exp, (lux, err, exp)
    assert err[0] < 0.005 * exp


@pytest.mark.radiance
def test_two_pane_sun_matches_rtrace(tmp_path, radiance):
    """The issue's pane (two dielectric faces 0.1 m apart): the direct sun equals rtrace -ab 0
    (9133 lux: Fresnel at both faces, absorption .98 per metre) to 1e-4."""
    p = write_scene(tmp_path, SUN.format(0.3, 0.2, 0.9) + PANE)
    lux, _ = daylum_lux(p, PTS, samples=64, target_error=0, direct_only=True)
    ref = rtrace_lux(radiance, p, PTS, "-ab", "0")
    assert np.allclose(lux, ref, rtol=1e-4), (lux, ref)
    assert ref[0] > 9000


@pytest.mark.radiance
def test_wedge_loses_the_sun_in_rtrace_and_is_named(tmp_path, radiance):
    """Faces 5.7 degrees apart deviate the sun by about 3 degrees: refracted shadow rays
    miss its 0.5 degree disc, in rtrace as here (both 0 at -ab 0). daylum names the sensors
    and widens their errors by the sun's direct light (what the deviated beam may bring)."""
    from daylum.scene import load
    from daylum.trace.caustics import sampling_warnings

    p = write_scene(tmp_path, SUN.format(0.3, 0.2, 0.9) + PANE.replace(
        "-2 -2 1.05  2 -2 1.05  2 2 1.05  -2 2 1.05", "-2 -2 1.45  2 -2 1.05  2 2 1.05  -2 2 1.45"))
    lux, _ = daylum_lux(p, PTS, samples=16, target_error=0, direct_only=True)
    ref = rtrace_lux(radiance, p, PTS, "-ab", "0")
    assert np.all(ref == 0) and np.all(lux == 0)
    notes, hidden = sampling_warnings(load(p), np.array(PTS, float))
    assert len(notes) == 1 and "sensors 1, 2 (of 2)" in notes[0] and "not parallel" in notes[0]
    assert notes[0].startswith(f"{p}:")
    d = np.array([0.3, 0.2, 0.9]) / np.linalg.norm([0.3, 0.2, 0.9])
    sun = 179 * 1e6 * 2 * np.pi * (1 - np.cos(np.radians(0.25))) * d[2]
    assert np.allclose(hidden, sun, rtol=1e-9)


def test_lens_and_thick_slab_are_named(tmp_path):
    """A dielectric ball in the sun is curved (named); a lamp behind a 0.5 m slab looks
    nearer by 0.5 (1 - 1/1.5): about (3.03 / 2.86)^2 - 1 = 12 % of its light is outside the
    solid angle light sampling uses; a parallel slab in the sun is not named."""
    from daylum.scene import load
    from daylum.trace.caustics import sampling_warnings

    ball = write_scene(tmp_path, SUN.format(0, 0, 1) + """
void dielectric g 0 0 5 1 1 1 1.5 0
g sphere lens 0 0 4 0 0 2 0.5
""", "ball.rad")
    notes, hidden = sampling_warnings(load(ball), np.array([[0, 0, 0, 0, 0, 1],
                                                            [3, 0, 0, 0, 0, 1]], float))
    assert len(notes) == 1 and "sensor 1 (of 2)" in notes[0] and "(curved)" in notes[0]
    assert hidden[0] > 9000 and hidden[1] == 0
    lamp = write_scene(tmp_path, """
void light lamp 0 0 3 100 100 100
lamp sphere bulb 0 0 4 0.5 0 3 0.1
void dielectric clear 0 0 5 1 1 1 1.5 0
!genbox clear slab 4 4 0.5 | xform -t -2 -2 1
""", "lamp.rad")
    notes, hidden = sampling_warnings(load(lamp, allow_exec=True),
                                      np.array([[0, 0, 0.01, 0, 0, 1]], float))
    assert len(notes) == 1 and "look nearer: up to 12." in notes[0], notes
    assert hidden[0] == 0
    pane = write_scene(tmp_path, SUN.format(0.3, 0.2, 0.9) + PANE, "pane.rad")
    assert sampling_warnings(load(pane), np.array(PTS, float))[0] == []


def test_grid_names_sensors_and_widens_errors(tmp_path, capsys):
    """daylum grid on the wedge: the warning names the dielectric's file:line and both
    sensors, their errors include the sun's direct light / sqrt(12), and the sensors that
    miss the target error are named."""
    from daylum.cli import main

    p = write_scene(tmp_path, SUN.format(0.3, 0.2, 0.9) + PANE.replace(
        "-2 -2 1.05  2 -2 1.05  2 2 1.05  -2 2 1.05", "-2 -2 1.45  2 -2 1.05  2 2 1.05  -2 2 1.45"))
    pts = tmp_path / "s.pts"
    pts.write_text("".join(" ".join(map(str, r)) + "\n" for r in PTS))
    out = tmp_path / "out.tsv"
    assert main(["grid", str(p), "-p", str(pts), "--samples", "64", "--target-error", "0",
                 "-f", "tsv", "-o", str(out), "--workers", "1"]) == 0
    err = capsys.readouterr().err
    assert f"{p}:5: sensors 1, 2 (of 2) see source 'sun' through dielectric 'bot'" in err
    rows = np.loadtxt(out, comments="#", skiprows=1 + sum(
        ln.startswith("#") for ln in out.read_text().splitlines()), ndmin=2)
    d = np.array([0.3, 0.2, 0.9]) / np.linalg.norm([0.3, 0.2, 0.9])
    sun = 179 * 1e6 * 2 * np.pi * (1 - np.cos(np.radians(0.25))) * d[2]
    assert np.all(rows[:, 7] >= sun / np.sqrt(12) - 0.005)  # the file rounds to 0.01
    assert main(["grid", str(p), "-p", str(pts), "--samples", "64", "--workers", "1",
                 "-o", str(out)]) == 0
    assert "sensors 1, 2 (of 2) did not reach the 1 % target error" in capsys.readouterr().err
