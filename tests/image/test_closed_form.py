"""Pictures of analytic scenes rendered by the real tracer.

Scene: an (effectively infinite) Lambertian floor of reflectance rho under a uniform sky of
radiance Ls over the whole upper hemisphere (glow source, 180 degrees), nothing else.
Closed forms: the floor's irradiance is E = pi * Ls (it sees the whole sky), its radiance is
L = rho * E / pi = rho * Ls (per RGB channel); a ray into the sky sees L = Ls.
"""

from __future__ import annotations

import numpy as np
import pytest

import daylum
from daylum.cli import main
from daylum.drivers.image import render
from daylum.picture import read_picture
from daylum.trace.view import View

LS = np.array([2.0, 3.0, 4.0])
RHO = np.array([0.5, 0.4, 0.25])
SCENE = f"""\
void glow sky_glow 0 0 4 {LS[0]} {LS[1]} {LS[2]} 0
sky_glow source sky 0 0 4 0 0 1 180
void plastic grey 0 0 5 {RHO[0]} {RHO[1]} {RHO[2]} 0 0
grey polygon floor 0 0 12  -1000 -1000 0  1000 -1000 0  1000 1000 0  -1000 1000 0
"""
DOWN = View(vp=(0, 0, 1), vd=(0, 0, -1), vu=(0, 1, 0), vh=40, vv=40)


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    path = tmp_path_factory.mktemp("floor") / "floor.rad"
    path.write_text(SCENE)
    return daylum.load(path)


def _check_mean(img, expect):
    """Image mean within 4 standard errors (from the pixel errors) of the closed form, and at
    least 95 % of pixels within 3.5 of their own standard errors (plus float32 rounding: with
    cosine sampling under a uniform sky every path carries exactly rho * Ls)."""
    rgb, se = img.rgb.reshape(-1, 3), img.rgb_stderr.reshape(-1, 3)
    mean_se = np.sqrt((se**2).sum(axis=0)) / len(rgb)
    assert np.all(np.abs(rgb.mean(axis=0) - expect) <= 4 * mean_se + 1e-4 * expect)
    assert np.mean(np.abs(rgb - expect) <= 3.5 * se + 1e-6 * expect) > 0.95


def test_diffuse_floor_radiance(scene):
    """L = rho * Ls on every pixel of a view looking down at the floor."""
    img = render(scene, DOWN, 24, 24, samples=16, seed=3, workers=1)
    assert img.valid.all()
    _check_mean(img, RHO * LS)


def test_sky_seen_directly(scene):
    """A camera looking up into the sky sees exactly Ls (no noise: the glow is hit directly)."""
    up = View(vp=(0, 0, 1), vd=(0, 0, 1), vu=(0, 1, 0), vh=60, vv=60)
    img = render(scene, up, 8, 8, samples=4, workers=1)
    assert np.allclose(img.rgb, LS, rtol=1e-6)


def test_irradiance_picture_cli(tmp_path, radiance):
    """-i: every pixel holds the floor's irradiance E = pi * Ls, written as an RGBE picture
    that real pvalue reads back with the same values."""
    (tmp_path / "floor.rad").write_text(SCENE)
    out = tmp_path / "irr.hdr"
    rc = main(
        [
            "image",
            str(tmp_path / "floor.rad"),
            "-i",
            "-vp",
            "0",
            "0",
            "1",
            "-vd",
            "0",
            "0",
            "-1",
            "-vu",
            "0",
            "1",
            "0",
            "-vh",
            "40",
            "-vv",
            "40",
            "-x",
            "16",
            "-y",
            "16",
            "--samples",
            "32",
            "--workers",
            "1",
            "-o",
            str(out),
        ]
    )
    assert rc == 0
    vals = np.array(radiance("pvalue", "-h", "-H", "-o", "-d", str(out)).split(), float)
    vals = vals.reshape(-1, 3)
    assert np.allclose(vals.mean(axis=0), np.pi * LS, rtol=0.02)
    assert np.allclose(
        read_picture(out).rgb.reshape(-1, 3).mean(axis=0), vals.mean(axis=0), rtol=1e-3
    )
