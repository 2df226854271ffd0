"""The rendering pipeline and `daylum image` with a stand-in tracer (direction -> colour).

The stand-in returns radiance (1 + Dx, 2 + Dy, 3 + Dz) for every ray, so each pixel must hold
the mean of that function over its jittered rays: checked against the directions of the same
view computed independently at the pixel centres, within the spread of a pixel.
"""

from __future__ import annotations

import numpy as np
import pytest

from daylum.cli import main
from daylum.drivers import image
from daylum.drivers.image import RayPaths, render
from daylum.drivers.rays import pixel_positions, view_rays
from daylum.picture import read_picture
from daylum.trace.view import View


class _StandIn:
    """A runner that stands in for the tracer: a camera ray's "radiance" is its direction +
    (1, 2, 3) with stderr 0.1; the cache's probes see no diffuse surface (no records)."""

    nworkers = 1
    calls: list = []

    def __init__(self, scene, settings, ctx=None):
        pass

    def map(self, job, rows, tasks):
        if not isinstance(job, RayPaths):
            return iter([np.zeros((0, 7)) for _ in tasks])
        self.calls.append((rows.shape[0], job.settings))
        return ((rows[i, 3:6] + np.array([1.0, 2.0, 3.0]), np.full((len(i), 3), 0.1),
                 np.full(len(i), job.settings.samples)) for i, _ in tasks)

    def close(self, ok=True):
        pass


@pytest.fixture
def stand_in(monkeypatch):
    _StandIn.calls.clear()
    monkeypatch.setattr(image, "local_runner", _StandIn)
    return _StandIn


def test_pixels_are_means_of_jittered_rays(stand_in):
    view = View(vp=(0, 0, 0), vd=(0, 1, 0), vh=60, vv=40)
    img = render(None, view, 30, 20, aa=3, samples=18, seed=4, workers=1)
    assert img.rgb.shape == (20, 30, 3)
    ((rays, settings),) = stand_in.calls
    assert rays == 9 * 600 and settings.samples == 2  # 18 paths over 3 x 3 rays
    centre = view_rays(view, *pixel_positions(30, 20)).dirs.reshape(20, 30, 3) + [1, 2, 3]
    # a pixel spans about 2 degrees: directions differ from the centre by < 0.02
    assert np.abs(img.rgb - centre).max() < 0.02
    assert img.rgb[0, 0, 2] > img.rgb[-1, 0, 2]  # top row looks up (+z)
    assert img.rgb[0, -1, 0] > img.rgb[0, 0, 0]  # right column looks to +x
    # stratified: 9 rays of stderr 0.1 -> 0.1 / 3
    assert np.allclose(img.rgb_stderr, 0.1 / 3)


def test_same_seed_same_picture_and_fisheye_corners(stand_in):
    view = View(type="a", vh=300, vv=300)
    a = render(None, view, 16, 16, aa=2, seed=7)
    b = render(None, view, 16, 16, aa=2, seed=7)
    c = render(None, view, 16, 16, aa=2, seed=8)
    assert np.array_equal(a.rgb, b.rgb) and not np.array_equal(a.rgb, c.rgb)
    assert not a.valid[0, 0] and a.valid[8, 8]
    assert np.all(a.rgb[0, 0] == 0)  # outside the fisheye circle


def test_cli_writes_header_and_png(stand_in, tmp_path, radiance):
    scene = tmp_path / "s.rad"
    scene.write_text("void plastic w 0 0 5 .5 .5 .5 0 0\nw sphere b 0 0 4 0 5 0 1\n")
    out, png = tmp_path / "v.hdr", tmp_path / "v.png"
    rc = main(
        [
            "image",
            str(scene),
            "-vtv",
            "-vp",
            "0",
            "0",
            "1",
            "-vd",
            "0",
            "1",
            "0",
            "-vh",
            "60",
            "-vv",
            "40",
            "-x",
            "64",
            "-y",
            "64",
            "-o",
            str(out),
            "--png",
            str(png),
            "--exposure",
            "0.5",
            "--samples",
            "4",
        ]
    )
    assert rc == 0
    info = radiance("getinfo", str(out))
    assert "VIEW= -vtv -vp 0 0 1 -vh 60 -vv 40" in info
    assert "EXPOSURE=5.000000e-01" in info and "FORMAT=32-bit_rle_rgbe" in info
    size = radiance("getinfo", "-d", str(out)).split(":")[1].split()
    # -pa 1 reduces y for a 60 x 40 degree view: 64 * tan(20 deg) / tan(30 deg) = 40.3
    assert size == ["-Y", "40", "+X", "64"]
    vals = np.array(radiance("pvalue", "-h", "-H", "-o", "-d", str(out)).split(), float)
    pic = read_picture(out)
    assert np.allclose(vals.reshape(40, 64, 3), pic.original(), rtol=1e-3)
    # the centre looks along +y: G = 2 + Dy = 3 (within RGBE rounding of 1/256)
    assert abs(pic.original()[20, 32, 1] - 3.0) < 3.0 / 200
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_bad_output_folder(stand_in, tmp_path, capsys):
    scene = tmp_path / "s.rad"
    scene.write_text("void plastic w 0 0 5 .5 .5 .5 0 0\nw sphere b 0 0 4 0 5 0 1\n")
    rc = main(["image", str(scene), "-o", str(tmp_path / "no" / "v.hdr")])
    assert rc == 2
    assert "does not exist" in capsys.readouterr().err
