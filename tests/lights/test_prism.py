"""prism1, prism2 and direct1: light redirection and virtual suns through prisms.

A closed room (black walls and floor, a 0.7 grey ceiling) with a 2 m x 1 m light-redirecting
panel high in its front wall (y = 0) under a sun from (0, -1, 1): the panel sends the sun's
light up onto the ceiling. Checked against real rtrace -I (-ab 0 for the redirected sun,
-ab 1 for the light the ceiling passes on, and for ordinary rays through the panel) and
against closed forms.
"""

from __future__ import annotations

import numpy as np
import pytest

from daylum.errors import SceneError
from tests.trace.tracehelp import daylum_lux, rtrace_lux, write_scene

L_SUN = 5e4
OMEGA = 2 * np.pi * (1 - np.cos(np.radians(0.533) / 2))

#: the sun's light travels along D0 = (0, .7071, -.7071); e = (0, .866, .5) goes up into the room
REDIRECT_CAL = """
{ shadow rays aim at their source (DxA..); ordinary rays all leave along (A1, A2, A3), which
  is not bidirectional, so only the DxA branch can bring a shadow ray to the sun }
aim = DxA*DxA + DyA*DyA + DzA*DzA - .5;
dx = if(aim, DxA, A1);
dy = if(aim, DyA, A2);
dz = if(aim, DzA, A3);
coef = A4 * abs(Rdot);
"""

#: two Householder reflections about m_k = normalize(d - e_k): light along d = (A1, A2, A3)
#: leaves along e_1 = (A4, A5, A6) or e_2 = (A7, A8, A9), and the reverse (bidirectional)
PRISM2_CAL = """
hh(ax, ay, az, bx, by, bz, i) : select(i, ax - bx, ay - by, az - bz)
    / sqrt((ax - bx)^2 + (ay - by)^2 + (az - bz)^2);
m1x = hh(A1, A2, A3, A4, A5, A6, 1); m1y = hh(A1, A2, A3, A4, A5, A6, 2);
m1z = hh(A1, A2, A3, A4, A5, A6, 3);
m2x = hh(A1, A2, A3, A7, A8, A9, 1); m2y = hh(A1, A2, A3, A7, A8, A9, 2);
m2z = hh(A1, A2, A3, A7, A8, A9, 3);
d1 = Dx*m1x + Dy*m1y + Dz*m1z;
d2 = Dx*m2x + Dy*m2y + Dz*m2z;
dx1 = Dx - 2*d1*m1x; dy1 = Dy - 2*d1*m1y; dz1 = Dz - 2*d1*m1z;
dx2 = Dx - 2*d2*m2x; dy2 = Dy - 2*d2*m2y; dz2 = Dz - 2*d2*m2z;
coef1 = arg(10) * abs(Rdot);
coef2 = arg(11);
"""

ROOM = """
void light sunlight
0
0
3 {L} {L} {L}
sunlight source sun
0
0
4 0 -1 1 0.533
void plastic ceil
0
0
5 .7 .7 .7 0 0
void plastic black
0
0
5 0 0 0 0 0
{panel_mat}
ceil polygon ceiling
0
0
12 0 0 3  4 0 3  4 4 3  0 4 3
black polygon floor
0
0
12 0 0 0  0 4 0  4 4 0  4 0 0
black polygon wall_back
0
0
12 0 4 0  0 4 3  4 4 3  4 4 0
black polygon wall_left
0
0
12 0 0 0  0 0 3  0 4 3  0 4 0
black polygon wall_right
0
0
12 4 0 0  4 4 0  4 4 3  4 0 3
black polygon wall_front_low
0
0
12 0 0 0  4 0 0  4 0 2  0 0 2
black polygon wall_front_l
0
0
12 0 0 2  1 0 2  1 0 3  0 0 3
black polygon wall_front_r
0
0
12 3 0 2  4 0 2  4 0 3  3 0 3
panel_mat polygon panel
0
0
12 1 0 2  3 0 2  3 0 3  1 0 3
"""

#: the outdoor ground in front of the window: a glow seen only through the panel
GROUND = """
void glow ground_glow
0
0
4 20 20 20 0
ground_glow polygon ground
0
0
12 -20 -0.5 -0.01  20 -0.5 -0.01  20 -40 -0.01  -20 -40 -0.01
"""

CEILING = [[2, 1, 2.99, 0, 0, -1], [1.5, 1.5, 2.99, 0, 0, -1], [2.5, 0.5, 2.99, 0, 0, -1]]
FLOOR = [[2, 1, 0.01, 0, 0, 1], [2, 2, 0.01, 0, 0, 1], [1, 3, 0.01, 0, 0, 1]]


def _room(tmp_path, panel_mat, cal, name, extra=""):
    (tmp_path / "redirect.cal").write_text(cal)
    return write_scene(tmp_path, ROOM.format(L=L_SUN, panel_mat=panel_mat) + extra, name)


def _agree(ours, err, ref, rel):
    """Within 3 daylum standard errors plus rel of rtrace's value (its own sampling)."""
    return np.all(np.abs(ours - ref) <= 3 * err + rel * np.abs(ref) + 1e-6)


@pytest.mark.radiance
@pytest.mark.parametrize("xform,e", [("", "0 0.8660254 0.5"), (" -rz 90", "0.8660254 0 0.5")])
def test_prism1_panel_carries_the_sun_onto_the_ceiling(tmp_path, radiance, xform, e):
    """Ceiling points see the virtual sun in the direction -e = (0, -.866, -.5): E = L w coef
    cos, with coef = 0.9 |Rdot| = 0.9 * 0.866 at the panel and cos = 0.5 at a downward
    sensor, 237.1 lux; the floor (black) gets the ceiling's reflection (-ab 1); DxA aims the
    shadow rays, ordinary rays are all sent along e. With the function's transform -rz 90 the
    same world direction e is given in the function's own coordinates (DxA.. are turned into
    them and the directions back), so the answers are the same."""
    nwords = 5 + len(xform.split())
    p = _room(tmp_path, f"void prism1 panel_mat\n{nwords} coef dx dy dz redirect.cal{xform}\n"
              f"0\n4 {e} 0.9\n", REDIRECT_CAL, "prism1.rad")
    exact = 179 * L_SUN * OMEGA * 0.9 * np.sqrt(0.75) * 0.5
    lux, err = daylum_lux(p, CEILING, samples=64, direct_only=True)
    ref0 = rtrace_lux(radiance, p, CEILING, "-ab", "0")
    assert np.allclose(lux, exact, rtol=2e-3)
    assert np.allclose(ref0, exact, rtol=2e-3)
    lux, err = daylum_lux(p, FLOOR, samples=2048, bounces=1)
    ref = rtrace_lux(radiance, p, FLOOR, "-ab", "1", "-ad", "8192", "-aa", "0", "-lw", "1e-5")
    assert np.all(ref > 5)
    assert _agree(lux, err, ref, 0.02)


@pytest.mark.radiance
@pytest.mark.parametrize("kind", ["prism2", "direct1"])
def test_prism2_and_direct1_two_redirections(tmp_path, radiance, kind):
    """Two redirections add: 0.9 |Rdot| of the sun up to the ceiling (as above, 237.1 lux)
    and 0.3 down along e_2 = (0, .5, -.866), a sun patch on the floor where the direct sun is
    blocked (E = 0.3 L w cos 30 deg = 158.0 lux); ordinary rays through the panel see the
    outdoor ground glow (-ab 1). direct1 takes prism2's arguments: rtrace (which does not
    know direct1) gets the same file with prism2."""
    mat = (f"void {kind} panel_mat\n9 coef1 dx1 dy1 dz1 coef2 dx2 dy2 dz2 redirect.cal\n0\n"
           "11 0 0.70710678 -0.70710678 0 0.8660254 0.5 0 0.5 -0.8660254 0.9 0.3\n")
    p = _room(tmp_path, mat, PRISM2_CAL, f"{kind}.rad", GROUND)
    ref_p = _room(tmp_path, mat.replace(kind, "prism2"), PRISM2_CAL, "ref.rad", GROUND)
    ceil_exact = 179 * L_SUN * OMEGA * 0.9 * np.sqrt(0.75) * 0.5
    patch = [[2, 1.4, 0.01, 0, 0, 1], [1.5, 1.6, 0.01, 0, 0, 1]]
    patch_exact = 179 * L_SUN * OMEGA * 0.3 * np.sqrt(0.75)
    lux, _ = daylum_lux(p, CEILING + patch, samples=64, direct_only=True)
    ref0 = rtrace_lux(radiance, ref_p, CEILING + patch, "-ab", "0")
    exact = np.r_[np.full(3, ceil_exact), np.full(2, patch_exact)]
    assert np.allclose(lux, exact, rtol=2e-3)
    assert np.allclose(ref0, exact, rtol=2e-3)
    # ordinary rays through both redirections (the ground glow) and the ceiling's light
    pts = FLOOR + [[2, 2, 2.5, 0, -1, 0], [2, 1, 1.2, 0, -1, 0.3]]
    lux, err = daylum_lux(p, pts, samples=2048, bounces=1)
    ref = rtrace_lux(radiance, ref_p, pts, "-ab", "1", "-ad", "8192", "-aa", "0",
                     "-lw", "1e-5")
    assert np.all(ref > 5)
    assert _agree(lux, err, ref, 0.02)


def test_straight_through_prism1_filters_the_sun(tmp_path):
    """A prism1 passing rays straight on with coef 0.3 is a 0.3 filter for the sun: the floor
    patch gets E = 0.3 L w cos 45 deg (closed form). (rtrace 6.0a makes no virtual source
    for a redirection that changes nothing and then miscounts its other sources, so it is
    not the reference here.)"""
    p = _room(tmp_path, "void prism1 panel_mat\n5 0.3 Dx Dy Dz .\n0\n0\n", "", "s.rad")
    pts = [[2, 2.5, 0.01, 0, 0, 1], [1.5, 2.4, 0.01, 0, 0, 1], [2, 1.5, 0.01, 0, 0, 1]]
    lux, _ = daylum_lux(p, pts, samples=64, direct_only=True)
    exact = 179 * L_SUN * OMEGA * 0.3 * np.sqrt(0.5)
    assert np.allclose(lux, [exact, exact, 0.0], rtol=2e-3, atol=1e-9)


MIRROR_CAL = """
{ a mirror: reflection about the normal, front side only }
dx = Dx + 2*Rdot*Nx;
dy = Dy + 2*Rdot*Ny;
dz = Dz + 2*Rdot*Nz;
coef = if(Rdot, A1, 0);
"""

SHELF = """
void light sunlight
0
0
3 5e4 5e4 5e4
sunlight source sun
0
0
4 0 -1 1 0.533
void plastic grey
0
0
5 .5 .5 .5 0 0
{shelf}
grey polygon floor
0
0
12 -2 -2 0  2 -2 0  2 2 0  -2 2 0
grey polygon roof
0
0
12 -2 -2 3  -2 2 3  2 2 3  2 -2 3
shelf_mat polygon shelf
0
0
12 -2 -2 1.5  2 -2 1.5  2 2 1.5  -2 2 1.5
"""


@pytest.mark.radiance
def test_mirror_prism1_light_shelf_is_a_mirror(tmp_path, radiance):
    """A prism1 whose function is a front-side mirror (coef 0.9) carries the sun onto the roof
    exactly as a 0.9 mirror light shelf does (rtrace with the mirror, -ab 2). rtrace itself
    puts a reflecting prism's virtual sun on the wrong side (daylum/lights/virtual.py), so
    the reference is rtrace's mirror; daylum's mirror and prism agree with it."""
    (tmp_path / "redirect.cal").write_text(MIRROR_CAL)
    pr = write_scene(tmp_path, SHELF.format(
        shelf="void prism1 shelf_mat\n5 coef dx dy dz redirect.cal\n0\n1 .9\n"), "prism.rad")
    mi = write_scene(tmp_path, SHELF.format(
        shelf="void mirror shelf_mat\n0\n0\n3 .9 .9 .9\n"), "mirror.rad")
    pts = [[0, 0, 2.9, 0, 0, 1], [1, 1, 2.9, 0, 0, 1], [0, -1.2, 2.0, 0, 0, -1],
           [0, -0.3, 2.5, 0, 0, -1]]
    lux_p, err_p = daylum_lux(pr, pts, samples=1024, bounces=2)
    lux_m, err_m = daylum_lux(mi, pts, samples=1024, bounces=2)
    ref = rtrace_lux(radiance, mi, pts, "-ab", "2", "-ad", "4096", "-aa", "0", "-lw", "1e-6")
    assert _agree(lux_p, err_p, ref, 0.03)
    assert _agree(lux_m, err_m, ref, 0.03)
    # the direct (virtual-sun) part alone: the same closed form for both, E = 0.9 L w cos 45
    d_p, _ = daylum_lux(pr, pts[3:], samples=64, direct_only=True)
    d_m, _ = daylum_lux(mi, pts[3:], samples=64, direct_only=True)
    exact = 179 * 5e4 * OMEGA * 0.9 * np.sqrt(0.5)
    assert np.allclose(d_p, exact, rtol=2e-3) and np.allclose(d_m, exact, rtol=2e-3)


def test_prism_argument_errors_name_file_and_line(tmp_path):
    """Too few string arguments, or an expression the function file does not define, stop
    with the file:line of the material."""
    import daylum.drivers
    import daylum.scene
    (tmp_path / "redirect.cal").write_text(MIRROR_CAL)
    bad = [("void prism2 pm\n5 coef dx dy dz redirect.cal\n0\n1 .9\n", "at least 9"),
           ("void prism1 pm\n5 coef dx dy nosuch redirect.cal\n0\n1 .9\n", "nosuch")]
    for mat, word in bad:
        p = write_scene(tmp_path, mat + "pm polygon p\n0\n0\n9 0 0 0 1 0 0 0 1 0\n", "bad.rad")
        with pytest.raises(SceneError) as ei:
            daylum.drivers.irradiance(daylum.scene.load(p), np.array([[0.2, 0.2, -1, 0, 0, 1]]),
                                    samples=4, workers=1)
        assert word in str(ei.value) and "bad.rad:1" in str(ei.value)


def test_coplanar_strips_make_one_virtual_source(tmp_path):
    """A shelf cut into 20 coplanar mirror strips (or prism strips) is one virtual sun (one
    shadow-ray cast per vertex, not 20) and lights the roof as the whole shelf does."""
    import daylum.scene
    from daylum.trace.integrator import Context

    (tmp_path / "redirect.cal").write_text(MIRROR_CAL)
    pts = [[0, -0.3, 2.5, 0, 0, -1], [0, -1.2, 2.0, 0, 0, -1], [0.7, -0.5, 2.2, 0, 0, -1]]
    for mat in ("void mirror shelf_mat\n0\n0\n3 .9 .9 .9\n",
                "void prism1 shelf_mat\n5 coef dx dy dz redirect.cal\n0\n1 .9\n"):
        one = write_scene(tmp_path, SHELF.format(shelf=mat), "one.rad")
        strips = "".join(
            f"shelf_mat polygon s{k}\n0\n0\n12 {-2 + k * .2:g} -2 1.5  {-1.8 + k * .2:g} -2 1.5"
            f"  {-1.8 + k * .2:g} 2 1.5  {-2 + k * .2:g} 2 1.5\n" for k in range(20))
        text = SHELF.format(shelf=mat).split("shelf_mat polygon shelf")[0] + strips
        many = write_scene(tmp_path, text, "many.rad")
        assert len(Context(daylum.scene.load(many)).lights.virtual) == 1
        a, _ = daylum_lux(one, pts, samples=64, direct_only=True)
        b, _ = daylum_lux(many, pts, samples=64, direct_only=True)
        assert np.all(a > 100) and np.allclose(a, b, rtol=1e-3)
