"""Local light sources through planar prisms (prism1, prism2, direct1): virtual sources.

The closed room of tests/lights/test_prism.py (black walls and floor, a 0.7 grey ceiling, a
2 m x 1 m prism panel high in the front wall y = 0, normal (0, -1, 0)) without the sun: a
small light outside, in front of the panel, whose light the panel redirects into the room.
A point sees the light's virtual source V = c - t |r / q| e: c the panel's centre, t the
distance from the light's centre S to c, r and q the cosines of rdir = (c - S) / t and of the
redirected direction e with the panel's normal (rtrace's position); the virtual source is the
light moved rigidly (its solid angle is the light's own), and the coefficient is evaluated
where the shadow ray meets the panel.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.lights.test_prism import REDIRECT_CAL, ROOM
from tests.trace.tracehelp import daylum_lux, rtrace_lux, write_scene

L_BULB = 1000.0
S = np.array([2.0, -1.5, 1.0])  # the light's centre
R_BULB = 0.05
C = np.array([2.0, 0.0, 2.5])  # the panel's centre
N = np.array([0.0, -1.0, 0.0])  # the panel's normal
E_UP = np.array([0.0, 0.8660254, 0.5])
E_DOWN = np.array([0.0, 0.5, -0.8660254])

BULB = f"""
void light bulb
0
0
3 {L_BULB} {L_BULB} {L_BULB}
bulb sphere ball
0
0
4 {S[0]} {S[1]} {S[2]} {R_BULB}
"""
#: a 0.2 m square light at S facing the panel
TILE = f"""
void light lamp
0
0
3 {L_BULB} {L_BULB} {L_BULB}
lamp polygon tile
0
0
12 1.9 -1.5 0.9  1.9 -1.5 1.1  2.1 -1.5 1.1  2.1 -1.5 0.9
"""

#: two redirections, each aiming shadow rays at their source (DxA..); ordinary rays leave
#: along (A1, A2, A3) or (A4, A5, A6)
PRISM2_AIM_CAL = """
aim = DxA*DxA + DyA*DyA + DzA*DzA - .5;
dx1 = if(aim, DxA, A1); dy1 = if(aim, DyA, A2); dz1 = if(aim, DzA, A3);
dx2 = if(aim, DxA, A4); dy2 = if(aim, DyA, A5); dz2 = if(aim, DzA, A6);
coef1 = A7 * abs(Rdot);
coef2 = A8;
"""

CEILING = [[2, 1, 2.99, 0, 0, -1], [1.5, 1.5, 2.99, 0, 0, -1], [2.5, 0.5, 2.99, 0, 0, -1],
           [2, 2, 2.99, 0, 0, -1]]
FLOOR = [[2, 1.5, 0.01, 0, 0, 1], [1.6, 1.8, 0.01, 0, 0, 1], [2.4, 1.3, 0.01, 0, 0, 1]]


def _room(tmp_path, panel_mat, cal, name, lamp=BULB):
    """The room without its sun (only the panel lets light in), with the lamp outside."""
    (tmp_path / "redirect.cal").write_text(cal)
    room = ROOM.format(L=0, panel_mat=panel_mat)
    room = room[room.index("void plastic ceil"):]
    return write_scene(tmp_path, room + lamp, name)


def _virtual(e):
    """rtrace's virtual source position for the light at S redirected along e at C."""
    rdir = (C - S) / np.linalg.norm(C - S)
    return C - np.linalg.norm(C - S) * abs((rdir @ N) / (e @ N)) * e


def _sphere_exact(pts, V, coef_of_rdot):
    """E = coef L omega cos (lux): omega the light's cone seen from x at V's distance, coef a
    function of |Rdot| of the shadow ray at the panel, cos the sensor's."""
    pts = np.asarray(pts, float)
    d = V - pts[:, :3]
    dist = np.linalg.norm(d, axis=1)
    w = d / dist[:, None]
    omega = 2 * np.pi * (1 - np.sqrt(1 - (R_BULB / dist) ** 2))
    return 179 * L_BULB * coef_of_rdot(np.abs(w @ N)) * omega * np.einsum(
        "ij,ij->i", w, pts[:, 3:])


def _agree(ours, err, ref, rel):
    """Within 3 daylum standard errors plus rel of rtrace's value (its own sampling)."""
    return np.all(np.abs(ours - ref) <= 3 * err + rel * np.abs(ref) + 1e-6)


def _prism1(e, coef=0.9, xform=""):
    """prism1 with REDIRECT_CAL: e (world) given in the function's coordinates (xform)."""
    if xform:  # -rz 90: the function's x axis is the world's y axis
        e = np.array([e[1], -e[0], e[2]])
    return (f"void prism1 panel_mat\n{5 + len(xform.split())} coef dx dy dz redirect.cal"
            f"{xform}\n0\n4 {e[0]:.9g} {e[1]:.9g} {e[2]:.9g} {coef}\n")


@pytest.mark.radiance
@pytest.mark.parametrize("xform", ["", " -rz 90"])
def test_prism1_panel_redirects_a_sphere_light_onto_the_ceiling(tmp_path, radiance, xform):
    """Ceiling points see the light's virtual source V (about (2, -1.5, 1.63)) through the
    panel: E = 0.9 |Rdot| L omega cos (closed form, omega the light's own cone at |V - x|);
    rtrace -ab 0 (virtual sources only) agrees with the same closed form. With the
    function's transform -rz 90 the same world direction is given in its own coordinates
    (DxA.. aimed at the light are turned into them too): the same answers."""
    p = _room(tmp_path, _prism1(E_UP, xform=xform), REDIRECT_CAL, "bulb.rad")
    exact = _sphere_exact(CEILING, _virtual(E_UP), lambda rd: 0.9 * rd)
    lux, _ = daylum_lux(p, CEILING, samples=64, direct_only=True)
    ref = rtrace_lux(radiance, p, CEILING, "-ab", "0")
    assert np.all(exact > 20)
    assert np.allclose(lux, exact, rtol=2e-3)
    assert np.allclose(ref, exact, rtol=2e-3)


@pytest.mark.radiance
@pytest.mark.parametrize("kind", ["light", "illum"])
def test_prism1_panel_redirects_a_polygon_light(tmp_path, radiance, kind):
    """A 0.2 m square light (or illum) facing the panel, redirected onto the ceiling: rtrace
    -ab 0 and daylum agree within 1 % (rtrace treats the virtual tile as a point-like source
    of the tile's area whose normal the redirection turns; daylum samples the moved tile)."""
    tile = TILE.replace("void light lamp", f"void {kind} lamp")
    p = _room(tmp_path, _prism1(E_UP), REDIRECT_CAL, "tile.rad", tile)
    lux, err = daylum_lux(p, CEILING, samples=64, direct_only=True)
    ref = rtrace_lux(radiance, p, CEILING, "-ab", "0")
    assert np.all(ref > 50)
    assert _agree(lux, err, ref, 0.01)


@pytest.mark.radiance
@pytest.mark.parametrize("kind", ["prism2", "direct1"])
def test_prism2_and_direct1_two_virtual_sources(tmp_path, radiance, kind):
    """Two redirections make two virtual sources of the one light: 0.9 |Rdot| of it up along
    e_1 onto the ceiling, 0.3 down along e_2 = (0, .5, -.866) onto the floor, each the closed
    form E = coef L omega cos at its own position V_k; rtrace -ab 0 (given prism2 for
    direct1, which it does not know) agrees."""
    args = "9 coef1 dx1 dy1 dz1 coef2 dx2 dy2 dz2 redirect.cal\n0\n8 {} {} 0.9 0.3\n".format(
        " ".join(f"{v:.9g}" for v in E_UP), " ".join(f"{v:.9g}" for v in E_DOWN))
    p = _room(tmp_path, f"void {kind} panel_mat\n{args}", PRISM2_AIM_CAL, f"{kind}.rad")
    ref_p = _room(tmp_path, f"void prism2 panel_mat\n{args}", PRISM2_AIM_CAL, "ref.rad")
    exact = np.r_[_sphere_exact(CEILING, _virtual(E_UP), lambda rd: 0.9 * rd),
                  _sphere_exact(FLOOR, _virtual(E_DOWN), lambda rd: 0.3 + 0 * rd)]
    lux, _ = daylum_lux(p, CEILING + FLOOR, samples=64, direct_only=True)
    ref = rtrace_lux(radiance, ref_p, CEILING + FLOOR, "-ab", "0")
    assert np.all(exact > 5)
    assert np.allclose(lux, exact, rtol=2e-3)
    assert np.allclose(ref, exact, rtol=2e-3)


@pytest.mark.radiance
def test_redirected_light_bounces_once_as_in_rtrace(tmp_path, radiance):
    """Floor sensors get the virtual source's light the ceiling passes on (-ab 1): daylum
    and rtrace -ab 1 agree within the noise."""
    p = _room(tmp_path, _prism1(E_UP), REDIRECT_CAL, "bounce.rad")
    lux, err = daylum_lux(p, FLOOR, samples=1024, bounces=1)
    ref = rtrace_lux(radiance, p, FLOOR, "-ab", "1", "-ad", "8192", "-aa", "0", "-lw", "1e-5")
    assert np.all(ref > 0.5)
    assert _agree(lux, err, ref, 0.02)


@pytest.mark.radiance
def test_straight_through_panel_counts_the_light_once(tmp_path, radiance):
    """A prism1 that passes rays straight on with coef 0.3 filters the light: the room with
    it equals the room with an open window and a 0.3 times dimmer light (everything outside
    is black, so a path crosses the window once on its way to the light). Scattered rays
    reach the light through the panel too; they add nothing where the virtual source counts
    it, else the direct part (about 70-90 % of these figures) would be counted twice.
    Reference: rtrace -ab 1 on the open window (rtrace makes no virtual source for a
    redirection that changes nothing and gives 0 with the panel)."""
    big = BULB.replace(f" {R_BULB}\n", " 0.3\n")  # a 0.3 m bulb: scattered rays find it
    p = _room(tmp_path, "void prism1 panel_mat\n5 0.3 Dx Dy Dz .\n0\n0\n", "", "s.rad", big)
    open_p = _room(tmp_path, "void plastic panel_mat\n0\n0\n5 0 0 0 0 0\n", "", "open.rad",
                   big.replace(f"3 {L_BULB} {L_BULB} {L_BULB}", f"3 {0.3 * L_BULB:g} "
                               f"{0.3 * L_BULB:g} {0.3 * L_BULB:g}"))
    open_p.write_text(open_p.read_text().replace("panel_mat polygon panel", "void polygon x"))
    pts = [[2, 0.8, 2.99, 0, 0, -1], [1.8, 0.6, 2.99, 0, 0, -1], [2.1, 0.4, 2.8, 0, -1, 0.3]]
    lux0, _ = daylum_lux(p, pts, samples=64, direct_only=True)
    ref0 = rtrace_lux(radiance, open_p, pts, "-ab", "0")
    assert np.all(ref0 > 500)
    assert np.allclose(lux0, ref0, rtol=3e-3)
    lux, err = daylum_lux(p, pts, samples=1024, bounces=1)
    ref = rtrace_lux(radiance, open_p, pts, "-ab", "1", "-ad", "8192", "-aa", "0",
                     "-lw", "1e-5")
    assert ref[2] > 1.1 * ref0[2]  # this sensor also sees the lit ceiling
    assert _agree(lux, err, ref, 0.02)


def test_mirror_like_prism1_gives_a_mirror_image(tmp_path):
    """A prism1 floor whose function is a front-side mirror (coef 0.8) under a sphere light
    (radiance L, radius r) 1 m up: its virtual source is the light's mirror image at
    (0, 0, -1), E = 0.8 L pi (r/d)^2 cos as for a 0.8 mirror (closed form; rtrace keeps a
    reflecting prism's virtual source on the light's side, so it is no reference here)."""
    from tests.lights.test_mirror_images import BULB_OVER_MIRROR, bulb_image_lux
    from tests.lights.test_prism import MIRROR_CAL

    (tmp_path / "redirect.cal").write_text(MIRROR_CAL)
    floor = "void prism1 pm\n5 coef dx dy dz redirect.cal\n0\n1 .8\n" \
            "pm polygon floor\n0\n0\n12 -3 -3 0  3 -3 0  3 3 0  -3 3 0"
    p = write_scene(tmp_path, BULB_OVER_MIRROR.format(floor=floor))
    pts, exact = bulb_image_lux()
    lux, _ = daylum_lux(p, pts, samples=256, direct_only=True)
    assert np.allclose(lux, exact, rtol=2e-3)


@pytest.mark.radiance
def test_spotlight_through_prism1(tmp_path, radiance):
    """A spotlight (25 degree cone aimed at the panel's centre, focal distance 1 m) through
    the prism1 panel: rtrace -ab 0 agrees within 1 % (the focal rule's distance: daylum
    measures it to the sampled point of the bulb, rtrace to its centre, -0.6 % for a direct
    spotlight too); ceiling points whose light leaves the bulb outside the cone are dark
    in both."""
    aim = (C - S) / np.linalg.norm(C - S)
    spot = BULB.replace(f"void light bulb\n0\n0\n3 {L_BULB} {L_BULB} {L_BULB}",
                        "void spotlight bulb\n0\n0\n7 1000 1000 1000 25 {:.9g} {:.9g} {:.9g}"
                        .format(*aim))
    p = _room(tmp_path, _prism1(E_UP), REDIRECT_CAL, "spot.rad", spot)
    pts = CEILING + [[1.0, 0.5, 2.99, 0, 0, -1], [3, 2.5, 2.99, 0, 0, -1]]
    lux, _ = daylum_lux(p, pts, samples=64, direct_only=True)
    ref = rtrace_lux(radiance, p, pts, "-ab", "0")
    assert np.all(ref[:4] > 10) and np.all(ref[4:] == 0)
    assert np.allclose(lux, ref, rtol=0.01, atol=1e-9)


#: a prism1 that ignores DxA: every ray is reflected about the plane normal to m = (d - e)
#: / |d - e|, so light along d = (A1, A2, A3) leaves along e = (A4, A5, A6) and the reverse
#: (bidirectional, no concentration)
HOUSEHOLDER_CAL = """
mx = (A1 - A4) / sqrt((A1-A4)^2 + (A2-A5)^2 + (A3-A6)^2);
my = (A2 - A5) / sqrt((A1-A4)^2 + (A2-A5)^2 + (A3-A6)^2);
mz = (A3 - A6) / sqrt((A1-A4)^2 + (A2-A5)^2 + (A3-A6)^2);
dm = Dx*mx + Dy*my + Dz*mz;
dx = Dx - 2*dm*mx; dy = Dy - 2*dm*my; dz = Dz - 2*dm*mz;
coef = A7;
"""


def test_function_without_dxa_keeps_the_light_its_virtual_source_misses(tmp_path,
                                                                         monkeypatch):
    """With a function that ignores DxA the virtual source made at the panel's centre is only
    near the light's real images (they move across the panel), so its shadow rays find part
    of the light (rtrace -ab 0: about 40 % here). Scattered rays redirected by the panel
    keep what they find outside the virtual source's solid angle, so the sum equals plain
    path tracing of the function (scattered rays only, no virtual source) within the noise;
    dropping all scattered light through the panel on the virtual source's side (Radiance's
    rule) would lose about 60 % of it."""
    import daylum.lights.virtual

    big = BULB.replace(f" {R_BULB}\n", " 0.3\n")
    mat = ("void prism1 panel_mat\n5 coef dx dy dz redirect.cal\n0\n"
           "7 0 0.70710678 0.70710678 0 0.8660254 0.5 0.9\n")
    p = _room(tmp_path, mat, HOUSEHOLDER_CAL, "hh.rad", big)
    pts = CEILING[:3]
    lux, err = daylum_lux(p, pts, samples=2048, bounces=1)
    monkeypatch.setattr(daylum.lights.virtual, "find_virtual_locals", lambda *a: [])
    ref, ref_err = daylum_lux(p, pts, samples=2048, bounces=1)
    assert np.all(ref > 300)
    assert np.all(np.abs(lux - ref) <= 3 * np.hypot(err, ref_err))
