"""brightdata and colordata on surfaces and on light sources, against real rtrace.

Closed form for the luminaire: a small flat light whose brightdata pattern is an ies2rad
(phi, theta) candela table gives E = I(theta, phi) cos(incidence) / d^2 at a sensor (lux),
with I interpolated linearly in the table (as Radiance's data files)."""

from __future__ import annotations

import numpy as np
import pytest

from tests.modifiers.helpers import SUN, close, daylum_radiance, down_rays, rtrace, write

IES = """IESNA:LM-63-2002
[TEST] daylum test luminaire
[MANUFAC] daylum
TILT=NONE
1 1000 1 7 5 1 2 0.2 0.2 0
1 1 20
0 15 30 45 60 75 90
0 22.5 45 67.5 90
1000 950 800 600 350 120 0
1000 940 780 580 330 110 0
1000 930 760 560 320 100 0
1000 940 780 580 330 110 0
1000 950 800 600 350 120 0
"""
PHI = np.array([0, 22.5, 45, 67.5, 90])
THETA = np.array([0, 15, 30, 45, 60, 75, 90])
CANDELA = np.array([[1000, 950, 800, 600, 350, 120, 0], [1000, 940, 780, 580, 330, 110, 0],
                    [1000, 930, 760, 560, 320, 100, 0], [1000, 940, 780, 580, 330, 110, 0],
                    [1000, 950, 800, 600, 350, 120, 0]], float)
HEIGHT = 6.0
SENSORS = np.array([[0, 0, 0, 0, 0, 1], [2, 0, 0, 0, 0, 1], [3, 2, 0, 0, 0, 1],
                    [0, 5, 0, 0, 0, 1], [4, 4, 1, 0, 0, 1], [3, 0, 2, -1, 0, 0]], float)


def _candela(theta, phi):
    from scipy.interpolate import RegularGridInterpolator

    f = RegularGridInterpolator((PHI, THETA), CANDELA)
    ph4 = np.abs(90 - np.mod(phi - 90, 180))      # quadrilateral symmetry, 0..90
    return f(np.column_stack([ph4, theta]))


def _closed_form(sensors):
    L = np.array([0, 0, HEIGHT])
    v = L - sensors[:, :3]
    d = np.linalg.norm(v, axis=1)
    w = v / d[:, None]
    theta = np.degrees(np.arccos(w[:, 2]))
    phi = np.degrees(np.arctan2(-w[:, 1], -w[:, 0])) % 360
    cosi = np.maximum(np.einsum("ij,ij->i", w, sensors[:, 3:]), 0)
    return _candela(theta, phi) * cosi / d**2


@pytest.fixture(scope="module")
def luminaire(tmp_path_factory, radiance):
    folder = tmp_path_factory.mktemp("ies")
    (folder / "lum.ies").write_text(IES)
    radiance("ies2rad", "-dm", "-t", "default", "-o", "lum", "lum.ies", cwd=folder)
    rad = (folder / "lum.rad").read_text()
    assert "brightdata" in rad and "flatcorr" in rad
    assert "'" in rad  # ies2rad quotes identifiers ('void'); daylum reads its file as written
    (folder / "room.rad").write_text(f"!xform -t 0 0 {HEIGHT} lum.rad\n")
    return folder


def test_ies2rad_luminaire_candela_closed_form_and_rtrace(luminaire, radiance):
    """ies2rad luminaire (real ies2rad): daylum lux = I cos / d^2 and = rtrace -I -ab 0."""
    import daylum.drivers
    import daylum.scene
    sc = daylum.scene.load(luminaire / "room.rad")
    res = daylum.drivers.irradiance(sc, SENSORS, samples=64, direct_only=True, seed=1,
                                  workers=1)
    expect = _closed_form(SENSORS)
    # the 0.2 m source at >= 4 m differs from a point source by < 0.6 %
    assert np.all(close(res.lux, expect, res.lux_stderr, rel=0.012)), (res.lux, expect)
    ref = rtrace(radiance, luminaire, "room.rad", SENSORS, irradiance=True) @ \
        np.array([0.265, 0.670, 0.065]) * 179
    assert np.all(close(res.lux, ref, res.lux_stderr, rel=0.01)), (res.lux, ref)


def test_luminaire_same_numbers_on_two_workers(luminaire):
    import daylum.drivers
    import daylum.scene
    sc = daylum.scene.load(luminaire / "room.rad")
    kw = dict(samples=16, direct_only=True, seed=5)
    a = daylum.drivers.irradiance(sc, SENSORS, workers=1, **kw)
    b = daylum.drivers.irradiance(sc, SENSORS, workers=2, **kw)
    assert np.array_equal(a.lux, b.lux)


DATA2 = """2
0 4 5
0 2 3
0.2 0.4 0.6
0.8 1.0 0.5
0.3 0.9 0.1
0.7 0.2 0.4
1.0 0.6 0.3
"""
DATA1 = "1\n0 4 3\n1 0.5 0.2\n"


def test_brightdata_and_colordata_patterns_vs_rtrace(tmp_path, radiance):
    """Floor colour from 2-D and 1-D data tables (with transforms) under a sun: L = rtrace."""
    scene = SUN + """
void colordata cd 13 f f f d2.dat d2b.dat d2.dat pat.cal Px Py -t 0.5 0.25 0
0 1 1.5
cd brightdata bd 6 g d1.dat pat.cal Px -s 2
0 0
bd plastic floor 0 0 5 .6 .5 .4 0 0
floor polygon fl 0 0 12 -1 -1 0  6 -1 0  6 4 0  -1 4 0
"""
    cal = "f(v) = A1 * v;\ng(v) = v * (1 + Py*0.1);\n"
    write(tmp_path, {"s.rad": scene, "d2.dat": DATA2, "d1.dat": DATA1, "pat.cal": cal,
                     "d2b.dat": DATA2.replace("0 2 3", "0 3 3")})
    rays = down_rays([[0.3, 0.2], [1.1, 1.7], [2.5, 0.9], [3.7, 2.2], [4.5, 3.5], [5.5, 0.1]])
    ref = rtrace(radiance, tmp_path, "s.rad", rays)
    got, err = daylum_radiance(tmp_path, "s.rad", rays, samples=4)
    assert np.all(close(got, ref, err, rel=0.005)), (got, ref)
    assert ref.std(axis=0).max() > 0.05 * ref.mean()      # the pattern really varies


def test_nan_reported_with_modifier_and_line(tmp_path):
    import daylum.drivers
    import daylum.scene
    from daylum.errors import DaylumError

    scene = SUN + """
void brightfunc ok 2 1 .
0 0
ok brightdata bad 4 h d1.dat pat.cal Px
0 0
bad plastic floor 0 0 5 .6 .5 .4 0 0
floor polygon fl 0 0 12 -1 -1 0  6 -1 0  6 4 0  -1 4 0
"""
    write(tmp_path, {"s.rad": scene, "d1.dat": DATA1, "pat.cal": "h(v) = sqrt(Px - 2);\n"})
    sc = daylum.scene.load(tmp_path / "s.rad")
    rays = down_rays([[3.0, 1.0], [0.5, 1.0]])
    with pytest.raises(DaylumError) as ei:
        daylum.drivers.radiance(sc, rays[:, :3], rays[:, 3:], samples=1, direct_only=True)
    msg = str(ei.value)
    assert "bad" in msg and "pat.cal:1" in msg, msg


def test_tilted_luminaire_vs_rtrace(luminaire, radiance):
    """The same ies2rad luminaire tilted and turned by !xform (the transform is appended to
    the brightdata's own xform words): its candela table turns with it, as in rtrace."""
    import daylum.drivers
    import daylum.scene
    (luminaire / "tilted.rad").write_text("!xform -rx 35 -rz 20 -t 0 0 3 lum.rad\n")
    sensors = np.array([[0, 0, 0, 0, 0, 1], [1, 0, 0, 0, 0, 1], [2, 1, 0, 0, 0, 1],
                        [0, 2, 0, 0, 0, 1], [-1, -2, 0, 0, 0, 1], [0, -1, 1, 0, 1, 0]], float)
    sc = daylum.scene.load(luminaire / "tilted.rad")
    res = daylum.drivers.irradiance(sc, sensors, samples=64, direct_only=True, seed=1,
                                  workers=1)
    ref = rtrace(radiance, luminaire, "tilted.rad", sensors, irradiance=True) @ \
        np.array([0.265, 0.670, 0.065]) * 179
    assert np.ptp(ref) > 0.5 * ref.max()
    assert np.all(close(res.lux, ref, res.lux_stderr, rel=0.01)), (res.lux, ref)


@pytest.mark.parametrize("prim,message", [
    ("void brightdata bd 4 g d2.dat pat.cal Px 0 0",
     "the data file has 2 dimensions but 1 coordinate expressions are given"),
    ("void colordata cd 8 g g g d2.dat d2.dat d2.dat pat.cal Px 0 0",
     "the data file has 2 dimensions but 1 coordinate expressions are given"),
    ("void texdata td 8 g g g d2.dat d2.dat d2.dat pat.cal Px 0 0",
     "the data files have 2 dimensions but 1 coordinate expressions are given"),
    ("void mixdata md 6 void void g d2.dat pat.cal Px 0 0",
     "the data file has 2 dimensions but 1 coordinate expressions are given"),
    ("void plasdata pd 4 g d2.dat pat.cal Dx 0 5 .5 .5 .5 0 0",
     "the data file has 2 dimensions but 1 coordinate functions are given"),
])
def test_too_few_data_coordinates_name_the_modifier(tmp_path, prim, message):
    """A data-driven modifier with fewer coordinates than its data has dimensions is an
    error at its file:line (checked before its function file is read)."""
    import daylum.scene
    from daylum.errors import DaylumError
    from daylum.trace.integrator import Context

    kind, name = prim.split()[1:3]
    if kind not in ("mixdata", "plasdata"):  # patterns and textures modify a material
        prim += f"\n{name} plastic m 0 0 5 .5 .5 .5 0 0"
        name = "m"
    scene = SUN + prim + f"\n{name} polygon fl 0 0 12 -1 -1 0  6 -1 0  6 4 0  -1 4 0\n"
    write(tmp_path, {"s.rad": scene, "d2.dat": DATA2, "pat.cal": "g(v) = v;\n"})
    with pytest.raises(DaylumError) as ei:
        Context(daylum.scene.load(tmp_path / "s.rad"))
    msg = str(ei.value)
    assert "s.rad:" in msg and message in msg, msg


def test_flat_luminaire_seen_edge_on_gives_no_light(tmp_path):
    """source.cal's flatcorr divides by Rdot; a point in the plane of a flat luminaire sees
    it exactly edge-on (Rdot = 0), where its projected area, and so its light, is 0: 0 lux,
    not an error about an infinite value. Below the panel the light is as without the
    pattern divided by the projected area's cosine: positive and finite."""
    import daylum.drivers
    import daylum.scene
    scene = """
void brightdata dist 4 flatcorr flat.dat source.cal src_theta 0 1 1
dist light lum 0 0 3 100 100 100
lum polygon panel 0 0 12  -0.5 -0.5 3  -0.5 0.5 3  0.5 0.5 3  0.5 -0.5 3
"""
    write(tmp_path, {"s.rad": scene, "flat.dat": "1\n0 180 2\n1 1\n"})
    sc = daylum.scene.load(tmp_path / "s.rad")
    sensors = np.array([[2.0, 0, 3, -1, 0, 0], [0, 0, 0, 0, 0, 1]])
    res = daylum.drivers.irradiance(sc, sensors, samples=64, direct_only=True, seed=1,
                                  workers=1)
    assert res.lux[0] == 0.0
    assert np.isfinite(res.lux[1]) and res.lux[1] > 0
