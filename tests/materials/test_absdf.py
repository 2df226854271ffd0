"""aBSDF (Klems data with peak extraction) and thin BSDF windows lit through, against closed
forms and real rtrace.

Scene: a horizontal window (60 m square at z = 0, normal up) under a sun at a Klems patch
centre; sensors 1 m below (or above, for light from below) facing the window.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.materials.klems_xml import N, patch_centres, projected_solid_angles, write_klems
from tests.modifiers.helpers import write

OMEGA_SUN = 2 * np.pi * (1 - np.cos(np.radians(0.25)))
WINDOW = "m polygon p 0 0 12 -30 -30 0  30 -30 0  30 30 0  -30 30 0\n"
ABSDF = "void aBSDF m 5 {xml} 0 1 0 .\n0\n0\n"
BSDF = "void BSDF m 6 0 {xml} 0 1 0 .\n0\n0\n"


def _sun(d):
    return (f"void light solar 0 0 3 1000 1000 1000\n"
            f"solar source sun 0 0 4 {d[0]:.12g} {d[1]:.12g} {d[2]:.12g} 0.5\n")


def _blurred(width, level):
    """Klems matrix: Lambertian level + a Gaussian peak of the given width (deg) about the
    straight-through patch pair (the diagonal)."""
    c = patch_centres()
    ang = np.degrees(np.arccos(np.clip(c @ c.T, -1, 1)))
    return level + 3.0 * np.exp(-(ang / width) ** 2)


def _daylum(folder, scene, sensors, **kw):
    import daylum.drivers
    import daylum.scene
    sc = daylum.scene.load(folder / scene)
    res = daylum.drivers.irradiance(sc, np.asarray(sensors, float), workers=1, seed=5, **kw)
    return res.rgb[:, 1], res.rgb_stderr[:, 1]


def _rtrace_I(radiance, folder, scene, sensors, *opts, repeat=1):
    oct_ = radiance("oconv", scene, cwd=folder, text=False)
    (folder / "scene.oct").write_bytes(oct_)
    inp = "".join(" ".join(f"{v:.9g}" for v in s) + "\n" for s in sensors for _ in range(repeat))
    out = radiance("rtrace", "-h", "-I", "-lw", "1e-9", *opts, "scene.oct", input=inp, cwd=folder)
    g = np.array([float(ln.split()[1]) for ln in out.splitlines() if ln.strip()])
    g = g.reshape(len(sensors), repeat)
    return g.mean(axis=1), g.std(axis=1, ddof=1) / np.sqrt(repeat) if repeat > 1 else 0 * g[:, 0]


@pytest.mark.parametrize("bounces", [0, 2])
def test_clear_absdf_passes_the_sun_closed_form(tmp_path, radiance, bounces):
    """Diagonal (clear) Klems matrix f_ii = tau / omega_i: the through part is tau, nothing
    scatters, so E = tau * E_sun * cos(theta) at any bounce count (no double counting), from
    either side; rtrace -ab 0 gives the same."""
    tau = 0.6
    m = np.diag(tau / projected_solid_angles())
    write_klems(tmp_path / "d.xml", {"Transmission Front": m, "Transmission Back": m})
    c = patch_centres()[45]
    for side in (+1, -1):
        sun = c * [1, 1, side]
        write(tmp_path, {"s.rad": _sun(sun) + ABSDF.format(xml="d.xml") + WINDOW})
        sensor = [[0.3, -0.2, -side, 0, 0, side]]
        want = tau * 1000 * OMEGA_SUN * c[2]
        got, _ = _daylum(tmp_path, "s.rad", sensor, samples=16, direct_only=bounces == 0,
                         bounces=max(bounces, 1))
        ref, _ = _rtrace_I(radiance, tmp_path, "s.rad", sensor, "-ab", "0")
        assert abs(got[0] / want - 1) < 0.002, got[0] / want
        assert abs(ref[0] / want - 1) < 0.002, ref[0] / want


@pytest.mark.parametrize("width, level", [(3.0, 0.05), (9.0, 0.05), (15.0, 0.0)])
def test_absdf_peak_extraction_vs_rtrace(tmp_path, radiance, width, level):
    """Peaks of several widths: the through part passed to a sensor by its shadow ray
    (rtrace -ab 0, where only it counts) is rtrace's to 0.2 %, including where rtrace finds
    no peak (too wide, or on the coarse outer patches)."""
    m = _blurred(width, level)
    write_klems(tmp_path / "b.xml", {"Transmission Front": m, "Transmission Back": m.T})
    got, ref = [], []
    for patch in (0, 5, 20, 45, 70, 100, 130):
        c = patch_centres()[patch]
        write(tmp_path, {"s.rad": _sun(c) + ABSDF.format(xml="b.xml") + WINDOW})
        sensor = [[0, 0, -1, 0, 0, 1]]
        got.append(_daylum(tmp_path, "s.rad", sensor, samples=8, direct_only=True)[0][0])
        ref.append(_rtrace_I(radiance, tmp_path, "s.rad", sensor, "-ab", "0")[0][0])
    got, ref = np.array(got), np.array(ref)
    assert np.all(np.abs(got - ref) <= 0.002 * ref + 1e-9), (got, ref)
    if width == 3.0:
        assert np.all(ref > 0)


@pytest.mark.parametrize("mat", [ABSDF, BSDF])
def test_window_light_with_one_bounce_vs_rtrace(tmp_path, radiance, mat):
    """The sun through the window plus what the window scatters (rtrace -ab 1, many ambient
    samples, -ss 0 -st 0). Thin BSDF (shadow rays blocked, so all of it comes by scattering at
    the window): within 4 combined standard errors. aBSDF: rtrace adds, for light sources
    only, a "surround" fill-in in the peak cone on top of the through part it already passed
    (an over-count daylum does not copy), so daylum is 0-5 % below rtrace there."""
    m = _blurred(9.0, 0.05)
    write_klems(tmp_path / "b.xml", {"Transmission Front": m, "Transmission Back": m.T})
    for patch in (0, 45):
        c = patch_centres()[patch]
        write(tmp_path, {"s.rad": _sun(c) + mat.format(xml="b.xml") + WINDOW})
        sensor = [[0, 0, -1, 0, 0, 1]]
        got, gerr = _daylum(tmp_path, "s.rad", sensor, samples=4096, bounces=1,
                            target_error=0)
        ref, rerr = _rtrace_I(radiance, tmp_path, "s.rad", sensor, "-ab", "1", "-ad", "8192",
                              "-as", "0", "-aa", "0", "-ss", "0", "-st", "0", repeat=6)
        tol = 4 * np.hypot(gerr[0], rerr[0])
        if mat == BSDF:
            assert abs(got[0] - ref[0]) <= tol, (got, gerr, ref, rerr)
            # shadow rays are blocked at a thin BSDF, as at rtrace -ab 0
            assert _daylum(tmp_path, "s.rad", sensor, samples=4, direct_only=True)[0][0] == 0
        else:
            assert 0.95 * ref[0] - tol <= got[0] <= ref[0] + tol, (got, gerr, ref, rerr)


@pytest.mark.parametrize("mat", [ABSDF, BSDF])
def test_peaked_window_under_uniform_sky_closed_form(tmp_path, radiance, mat):
    """Uniform sky L over a large horizontal window with a peaked Klems matrix f(l, v): the
    sensor below gets E = L sum_v sum_l f(l, v) omega_l omega_v (omega: projected solid
    angles), whether the peak passes straight (aBSDF) or scatters (BSDF); rtrace -ab 2 too."""
    from tests.materials.klems_xml import projected_solid_angles as psa

    m = _blurred(9.0, 0.05)
    write_klems(tmp_path / "b.xml", {"Transmission Front": m, "Transmission Back": m.T})
    L = 10.0
    sky = f"void glow skyglow 0 0 4 {L} {L} {L} 0\nskyglow source sky 0 0 4 0 0 1 180\n"
    big = WINDOW.replace("30", "300")
    write(tmp_path, {"s.rad": sky + mat.format(xml="b.xml") + big})
    want = L * psa() @ m @ psa()
    sensor = [[0, 0, -1, 0, 0, 1]]
    got, err = _daylum(tmp_path, "s.rad", sensor, samples=2048, bounces=2, target_error=0)
    ref, rerr = _rtrace_I(radiance, tmp_path, "s.rad", sensor, "-ab", "2", "-ad", "1024",
                          "-as", "0", "-aa", "0", "-st", "0", repeat=3)
    assert abs(got[0] - want) <= 4 * err[0] + 0.003 * want, (got, err, want)
    assert abs(ref[0] - want) <= 4 * rerr[0] + 0.005 * want, (ref, rerr, want)
    assert err[0] < 0.05 * want


def _view_factor(a, h):
    """Sensor h below the centre of a square of half-side a, facing it: 4 x the corner
    rectangle factor (1 / 2 pi) [X / sqrt(1+X^2) atan(Y / sqrt(1+X^2)) + (X <-> Y)]."""
    x = a / h
    q = x / np.sqrt(1 + x * x) * np.arctan(x / np.sqrt(1 + x * x))
    return 4 * (2 * q) / (2 * np.pi)


def test_diffusing_bsdf_window_under_uniform_sky_closed_form(tmp_path):
    """Perfectly diffusing Klems matrix f = tau / pi under a uniform sky of radiance L (upper
    hemisphere): the window gets E_w = pi L, sends tau L downwards in every direction, so a
    sensor h below sees E = pi tau L F (F the square's view factor, 0.9993 here). The sky is a
    glow, so (as with rtrace -ab) it reaches the sensor through the window at 2 bounces."""
    tau, L = 0.45, 10.0
    m = np.full((N, N), tau / np.pi)
    write_klems(tmp_path / "u.xml", {"Transmission Front": m, "Transmission Back": m})
    sky = f"void glow skyglow 0 0 4 {L} {L} {L} 0\nskyglow source sky 0 0 4 0 0 1 180\n"
    write(tmp_path, {"s.rad": sky + BSDF.format(xml="u.xml") + WINDOW})
    got, err = _daylum(tmp_path, "s.rad", [[0, 0, -1, 0, 0, 1], [0.5, 0, -1, 0, 0, 1]],
                       samples=1024, bounces=2)
    want = np.pi * tau * L * _view_factor(30.0, 1.0)
    assert np.all(np.abs(got - want) <= 4 * err + 0.002 * want), (got, err, want)
    assert np.all(err < 0.02 * want)


@pytest.mark.parametrize("thick, side", [(0.01, +1), (0.01, -1), (-0.01, +1)])
def test_bsdf_with_thickness_is_a_proxy_as_in_rtrace(tmp_path, radiance, thick, side):
    """A BSDF with a thickness stands for geometry behind it (rtrace's proxy rule): shadow
    rays pass it unaltered (E = E_sun cos at -ab 0), rays reaching its hidden side (the back
    for thick > 0, the front for thick < 0) pass straight on, and from the visible side it
    scatters as usual, so there -ab 1 adds the window's transmission on top."""
    m = _blurred(9.0, 0.05)
    write_klems(tmp_path / "b.xml", {"Transmission Front": m, "Transmission Back": m.T})
    c = patch_centres()[45]
    mat = f"void BSDF m 6 {thick} b.xml 0 1 0 .\n0\n0\n"
    write(tmp_path, {"s.rad": _sun(c * [1, 1, side]) + mat + WINDOW})
    sensor = [[0, 0, -side, 0, 0, side]]
    e_sun = 1000 * OMEGA_SUN * c[2]
    got0, _ = _daylum(tmp_path, "s.rad", sensor, samples=4, direct_only=True)
    assert abs(got0[0] / e_sun - 1) < 0.002
    got, gerr = _daylum(tmp_path, "s.rad", sensor, samples=2048, bounces=1, target_error=0)
    ref, rerr = _rtrace_I(radiance, tmp_path, "s.rad", sensor, "-ab", "1", "-ad", "4096",
                          "-as", "0", "-aa", "0", "-st", "0", repeat=4)
    assert abs(got[0] - ref[0]) <= 4 * np.hypot(gerr[0], rerr[0]) + 0.002 * ref[0]
    hidden = (thick > 0) == (side > 0)          # the sensor's rays reach the hidden side
    assert (got[0] / e_sun < 1.001) if hidden else (got[0] / e_sun > 1.2)


def test_patterned_absdf_colours_the_through_part(tmp_path, radiance):
    """A colorfunc (0.9 0.5 0.2) on a clear aBSDF: the shadow ray's through part takes the
    pattern's colour (rtrace -ab 0), E = tau E_sun cos(theta) (0.9, 0.5, 0.2)."""
    tau = 0.6
    m = np.diag(tau / projected_solid_angles())
    write_klems(tmp_path / "d.xml", {"Transmission Front": m, "Transmission Back": m})
    c = patch_centres()[45]
    mat = "void colorfunc pat 4 0.9 0.5 0.2 . 0 0\n" + ABSDF.format(xml="d.xml").replace(
        "void aBSDF", "pat aBSDF")
    write(tmp_path, {"s.rad": _sun(c) + mat + WINDOW})
    sensor = [[0.3, -0.2, -1, 0, 0, 1]]
    import daylum.drivers
    import daylum.scene
    res = daylum.drivers.irradiance(daylum.scene.load(tmp_path / "s.rad"), np.array(sensor,
                                  float), samples=4, direct_only=True, workers=1)
    oct_ = radiance("oconv", "s.rad", cwd=tmp_path, text=False)
    (tmp_path / "scene.oct").write_bytes(oct_)
    out = radiance("rtrace", "-h", "-I", "-ab", "0", "scene.oct", input="0.3 -0.2 -1 0 0 1\n",
                   cwd=tmp_path)
    ref = np.array(out.split()[:3], float)
    want = tau * 1000 * OMEGA_SUN * c[2] * np.array([0.9, 0.5, 0.2])
    assert np.allclose(res.rgb[0], want, rtol=0.002), (res.rgb[0], want)
    assert np.allclose(ref, want, rtol=0.002), (ref, want)
