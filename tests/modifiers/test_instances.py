"""Patterns, textures and mixtures on surfaces inside instances run in the instance's own
coordinates (as Radiance's object transform): an instanced, rotated and scaled patterned
floor seen from above gives rtrace's radiance on the same scene (octree instance there)."""

from __future__ import annotations

import numpy as np

from tests.modifiers.helpers import SUN, close, daylum_radiance, down_rays, rtrace, write

SUB = """
void colorfunc stripes 4 .5+.4*sin(3*Px) .6 .5+.4*cos(2*Py) .
0 0
void texfunc wave 4 .3*sin(4*Px) 0 0 .
0 0
wave plastic floor 0 0 5 .6 .6 .6 0 0
stripes plastic red 0 0 5 .7 .2 .2 0 0
void mixfunc mix 4 red floor if(Px-1,1,0) .
0 0
mix polygon fl 0 0 12 0 0 0  3 0 0  3 2 0  0 2 0
"""
XF = "-rz 30 -s 1.5 -t 1 0.5 0"


def test_patterns_in_instance_coordinates(tmp_path, radiance):
    write(tmp_path, {"sub.rad": SUB})
    (tmp_path / "sub.oct").write_bytes(radiance("oconv", "sub.rad", cwd=tmp_path, text=False))
    n = 1 + len(XF.split())
    write(tmp_path, {"r.rad": SUN + f"void instance in {n} sub.oct {XF} 0 0\n",
                     "d.rad": SUN + f"void instance in {n} sub.rad {XF} 0 0\n"})
    rays = down_rays([[1.5, 1.5], [2.2, 2.0], [3.0, 3.2], [1.2, 3.0], [2.6, 4.0], [3.8, 2.9]])
    ref = rtrace(radiance, tmp_path, "r.rad", rays)
    got, err = daylum_radiance(tmp_path, "d.rad", rays, samples=4)
    assert np.all(ref > 0)
    assert np.all(close(got, ref, err, rel=0.005)), (got, ref)


def test_instanced_luminaire_pattern_in_instance_coordinates(tmp_path, radiance):
    """A brightdata light inside a rotated instance: its distribution turns with the
    instance (Radiance evaluates source patterns in the object's coordinates). Note: rtrace
    never samples lights inside instances; daylum does (a difference of the light table)."""
    write(tmp_path, {"lum.rad": """
void brightdata dist 4 f d.dat d.cal Acos(Dz)/DEGREE
0
0
dist light l 0 0 3 5 5 5
l polygon p 0 0 12 -.1 -.1 0  -.1 .1 0  .1 .1 0  .1 -.1 0
""", "d.dat": "1\n0 90 4\n1 0.8 0.3 0.05\n", "d.cal": "f(v) = v / Rdot;\n"})
    (tmp_path / "lum.oct").write_bytes(radiance("oconv", "lum.rad", cwd=tmp_path, text=False))
    xf = "-rx 40 -rz 25 -t 0 0 3"
    n = 1 + len(xf.split())
    write(tmp_path, {"r.rad": f"void instance in {n} lum.oct {xf} 0 0\n",
                     "d.rad": f"void instance in {n} lum.rad {xf} 0 0\n"})
    # rtrace does not use lights inside instances as sources, so the luminaire is looked at:
    # camera rays from floor points to its centre see its patterned radiance
    pts = np.array([[0, 0], [1, 0], [2, 1], [0, 2], [-1, -2], [0.5, -2]], float)
    org = np.column_stack([pts, np.zeros(len(pts))])
    d = np.array([0, 0, 3.0]) - org
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    rays = np.column_stack([org, d])
    ref = rtrace(radiance, tmp_path, "r.rad", rays)[:, 1]
    got, err = daylum_radiance(tmp_path, "d.rad", rays, samples=1)
    assert np.ptp(ref) > 0.3 * ref.max()
    assert np.all(close(got[:, 1], ref, err[:, 1], rel=0.005)), (got, ref)


def test_patterned_glass_in_an_instance_matches_the_flat_scene(tmp_path):
    """A patterned glass pane instanced with -t 3 0 0 lets through the same sky as the pane
    written out by xform: the pattern (Px < 0: 0.2, else 1) runs in the pane's own
    coordinates for glass too (it ran in world coordinates, giving 0.9 instead of 0.18 of
    the sky at x = 2.5)."""
    import daylum.drivers
    import daylum.scene
    write(tmp_path, {
        "pane.rad": "void brightfunc stripes 2 st stripe.cal 0 0\n"
                    "stripes glass g 0 0 3 .9 .9 .9\n"
                    "g polygon pane 0 0 12 -1 -1 1  1 -1 1  1 1 1  -1 1 1\n",
        "stripe.cal": "st = if(Px, 1, 0.2);\n",
        "flat.rad": "void glow sk 0 0 4 10 10 10 0\nsk source skyd 0 0 4 0 0 1 180\n"
                    "!xform -t 3 0 0 pane.rad\n",
        "inst.rad": "void glow sk 0 0 4 10 10 10 0\nsk source skyd 0 0 4 0 0 1 180\n"
                    "void instance i 5 pane.rad -t 3 0 0 0 0\n"})
    org = np.array([[2.5, 0, 0], [3.5, 0, 0]])
    up = np.array([[0, 0, 1.0], [0, 0, 1.0]])
    got = [daylum.drivers.radiance(daylum.scene.load(tmp_path / f), org, up, samples=16,
                                 workers=1).rgb[:, 0] for f in ("flat.rad", "inst.rad")]
    assert np.allclose(got[0], got[1], rtol=1e-9)
    assert got[0][0] < 0.3 * got[0][1]  # the dim stripe is seen at x = 2.5
