"""A view through clear glass: both what is seen through the pane and what it reflects are
traced for every camera ray (as rpict does), so such pixels carry no sampling noise.

Scene: a uniform glow source all round (radiance Ls), a large glass pane at y = 1 in front of
the camera, and behind the camera a large glow wall (radiance Lw) that the pane reflects.
Closed form per pixel: L = T(c) Ls + R(c) Lw, with T, R the pane's transmission and
reflection at the incidence cosine c of the pixel's ray (daylum.materials.glass, Radiance's
formulas); with one path per pixel every pixel must equal it to float32 rounding. Before the
split, one path chose transmission or reflection at random and pixels were either
T Ls / p or R Lw / (1 - p).
"""

from __future__ import annotations

import numpy as np

import daylum
from daylum.drivers.image import render
from daylum.drivers.rays import pixel_positions, view_rays
from daylum.materials.glass import coefficients
from daylum.trace.view import View

LS = np.array([2.0, 3.0, 4.0])
LW = np.array([0.5, 0.2, 0.1])
SCENE = f"""\
void glow sky_glow 0 0 4 {LS[0]} {LS[1]} {LS[2]} 0
sky_glow source sky 0 0 4 0 0 1 360
void glow wall_glow 0 0 4 {LW[0]} {LW[1]} {LW[2]} 0
wall_glow polygon wall 0 0 12  -500 -3 -500  -500 -3 500  500 -3 500  500 -3 -500
void glass pane_glass 0 0 3 0.96 0.9 0.8
pane_glass polygon pane 0 0 12  -500 1 -500  500 1 -500  500 1 500  -500 1 500
"""


def test_pixels_through_glass_are_exact(tmp_path):
    path = tmp_path / "pane.rad"
    path.write_text(SCENE)
    scene = daylum.load(path)
    view = View(vp=(0, 0, 0), vd=(0.3, 1, 0.2), vu=(0, 0, 1), vh=70, vv=50)
    w, h = 24, 18
    img = render(scene, view, w, h, aa=1, samples=1, workers=1, cache="off", direct_only=True)
    rays = view_rays(view.frame(), *pixel_positions(w, h))
    c = np.abs(rays.dirs[:, 1])
    n = len(c)
    T, R = coefficients(np.tile([0.96, 0.9, 0.8], (n, 1)), np.full(n, 1.52), c)
    expect = (T * LS + R * LW).reshape(h, w, 3)
    assert np.allclose(img.rgb, expect, rtol=2e-6)



def _meets(o, d, c, r):
    """(n,) bool: rays o + t d (t > 0) meet the sphere (centre c, radius r)."""
    oc = o - c
    b = np.einsum("ij,ij->i", oc, d)
    disc = b * b - (np.einsum("ij,ij->i", oc, oc) - r * r) * np.einsum("ij,ij->i", d, d)
    return (disc > 0) & (-b + np.sqrt(np.maximum(disc, 0)) > 0)


def test_split_glass_beside_a_dielectric(tmp_path):
    """Camera rays that meet glass (split) and a dielectric (which adds refraction state) in
    the same bounce: the spawned lanes get that state too. Pixels whose ray and whose
    reflection in the pane both miss the ball equal the exact pixels of the scene without it
    (test above); pixels that see the ball differ."""
    centre, radius = np.array([0.3, 0.6, 0.05]), 0.12
    ball = ("void dielectric clear 0 0 5 .98 .98 .98 1.5 0\n"
            f"clear sphere ball 0 0 4 {centre[0]} {centre[1]} {centre[2]} {radius}\n")
    view = View(vp=(0, 0, 0), vd=(0.3, 1, 0.2), vu=(0, 0, 1), vh=70, vv=50)
    w, h = 24, 18
    imgs = []
    for extra in ("", ball):
        path = tmp_path / f"pane{len(extra)}.rad"
        path.write_text(SCENE + extra)
        imgs.append(render(daylum.load(path), view, w, h, aa=1, samples=1, workers=1,
                           cache="off", direct_only=True).rgb.reshape(-1, 3))
    rays = view_rays(view.frame(), *pixel_positions(w, h))
    d = rays.dirs
    hit = d * (1.0 / d[:, 1])[:, None]  # on the pane (y = 1)
    seen = _meets(np.zeros_like(d), d, centre, radius)
    seen |= _meets(hit, d * [1, -1, 1], centre, radius)
    assert 0 < seen.sum() < len(seen) // 2
    assert np.all(np.isfinite(imgs[1]))
    assert np.allclose(imgs[1][~seen], imgs[0][~seen], rtol=2e-6)
    assert not np.allclose(imgs[1][seen], imgs[0][seen], rtol=1e-3)
