"""Pictures of a small closed room compared with real rpict renderings of the same view.

The room (4 x 4 x 3 m, plastic walls, a ceiling luminaire out of view) is rendered by rpict
with pure Monte Carlo ambient sampling (-aa 0 -ad 1024 -ab 3 -lw 1e-4, one sample per pixel
at its centre) and by daylum with 3 bounces. Compared: the mean luminance of the view and
the mean of each of 4 x 4 regions, within 3 daylum standard errors plus a margin for rpict's
own noise (1.5 % on the mean, 4 % per region).
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

import daylum
from daylum.drivers.image import render
from daylum.picture import read_picture
from daylum.trace.view import resolution, view_from_args

pytestmark = pytest.mark.radiance

ROOM = """\
void plastic wall 0 0 5 .6 .5 .4 0 0
void plastic floor_m 0 0 5 .3 .3 .3 0 0
void light lamp 0 0 3 20 20 20
floor_m polygon floor 0 0 12  0 0 0  0 4 0  4 4 0  4 0 0
wall polygon ceiling 0 0 12  0 0 3  4 0 3  4 4 3  0 4 3
wall polygon north 0 0 12  0 4 0  0 4 3  4 4 3  4 4 0
wall polygon west 0 0 12  0 0 0  0 0 3  0 4 3  0 4 0
wall polygon east 0 0 12  4 0 0  4 4 0  4 4 3  4 0 3
wall polygon south 0 0 12  0 0 0  4 0 0  4 0 3  0 0 3
lamp polygon lamp1 0 0 12  1.5 1.5 2.99  1.5 2.5 2.99  2.5 2.5 2.99  2.5 1.5 2.99
"""
VIEW = ["-vtv", "-vp", "3.6", "0.4", "1.6", "-vd", "-1", "1", "-0.45", "-vh", "70", "-vv", "60"]
AMB = ["-ab", "3", "-aa", "0", "-ad", "1024", "-lw", "1e-4", "-ps", "1", "-pj", "0"]
LUM = np.array([0.265, 0.670, 0.065]) * 179


@pytest.fixture(scope="module")
def room(tmp_path_factory, radiance):
    d = tmp_path_factory.mktemp("room")
    (d / "room.rad").write_text(ROOM)
    (d / "room.oct").write_bytes(radiance("oconv", "room.rad", cwd=d, text=False))
    return d


def _view(opts=VIEW):
    """The View of a Radiance option list (option, then its values up to the next -v)."""
    pairs, i = [], 0
    while i < len(opts):
        j = i + 1
        while j < len(opts) and not opts[j].startswith("-v"):
            j += 1
        pairs.append((opts[i], opts[i + 1 : j]))
        i = j
    return view_from_args(pairs)


def _regions(lum, n=4):
    h, w = lum.shape
    return lum[: h // n * n, : w // n * n].reshape(n, h // n, n, w // n).mean(axis=(1, 3))


def _compare(radiance, room, extra, samples=96):
    pic = radiance(
        "rpict", *VIEW, "-x", "24", "-y", "24", *AMB, *extra, "room.oct", cwd=room, text=False
    )
    (room / "ref.hdr").write_bytes(pic)
    ref = read_picture(room / "ref.hdr").original() @ LUM
    view = _view()
    w, h, _ = resolution(view, 24, 24)
    img = render(
        daylum.load(room / "room.rad"),
        view,
        w,
        h,
        irradiance=bool(extra),
        samples=96,
        bounces=3,
        seed=5,
    )
    lum = img.rgb @ LUM
    se = img.rgb_stderr @ LUM
    assert lum.shape == ref.shape
    mean_se = np.sqrt((se**2).sum()) / se.size
    assert abs(lum.mean() - ref.mean()) <= 3 * mean_se + 0.015 * ref.mean()
    n = 4
    bh, bw = h // n, w // n
    reg_se = np.sqrt(_regions(se**2) / (bh * bw))
    assert np.all(np.abs(_regions(lum) - _regions(ref)) <= 3 * reg_se + 0.04 * _regions(ref))
    return img


def test_radiance_picture_matches_rpict(radiance, room):
    """With the irradiance cache (the default: paths end at the first diffuse hit, the
    interreflected light interpolated from records)."""
    img = _compare(radiance, room, [])
    assert img.settings["cache_records"] > 50


def test_picture_without_cache_matches_rpict(radiance, room, monkeypatch):
    """--cache off: every path traced in full."""
    import daylum.drivers.image as cam

    real = cam.render

    def render_off(*a, **kw):
        return real(*a, cache="off", **kw)

    monkeypatch.setattr(sys.modules[__name__], "render", render_off)
    img = _compare(radiance, room, [])
    assert img.settings["cache_records"] == 0


def test_irradiance_picture_matches_rpict_i(radiance, room):
    _compare(radiance, room, ["-i", "-ad", "512"], samples=32)


def test_same_seed_same_picture_any_workers(room):
    """Chunks are fixed and seeded by (seed, chunk): 1 and 2 workers give identical pixels."""
    import daylum.drivers.image as cam

    scene = daylum.load(room / "room.rad")
    view = _view()
    old = cam.CHUNK_RAYS
    cam.CHUNK_RAYS = 300  # several chunks for a small picture
    try:
        a = render(scene, view, 16, 12, samples=4, seed=9, workers=1)
        b = render(scene, view, 16, 12, samples=4, seed=9, workers=2)
        c = render(scene, view, 16, 12, samples=4, seed=10, workers=1)
    finally:
        cam.CHUNK_RAYS = old
    assert np.array_equal(a.rgb, b.rgb)
    assert not np.array_equal(a.rgb, c.rgb)


def test_aft_clipping_like_rpict(radiance, room):
    """-va 3.2: what lies beyond the aft plane is black in rpict; the same pixels (and only
    those) are black in daylum's picture (pixel centres in both: -pj 0 and --aa 1)."""
    opts = [
        "-vtv",
        "-vp",
        "2",
        "0.2",
        "1.5",
        "-vd",
        "0",
        "1",
        "0.1",
        "-vh",
        "80",
        "-vv",
        "80",
        "-va",
        "3.2",
        "-x",
        "20",
        "-y",
        "20",
    ]
    pic = radiance(
        "rpict", *opts, "-ab", "1", "-ps", "1", "-pj", "0", "room.oct", cwd=room, text=False
    )
    (room / "aft.hdr").write_bytes(pic)
    ref = read_picture(room / "aft.hdr").rgb.sum(axis=2)
    from daylum.cli import main

    out = room / "aft_daylum.hdr"
    assert (
        main(
            [
                "image",
                str(room / "room.rad"),
                *opts,
                "--aa",
                "1",
                "--samples",
                "2",
                "--workers",
                "1",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    got = read_picture(out).rgb.sum(axis=2)
    assert (ref == 0).any() and (ref > 0).any()
    assert np.array_equal(got == 0, ref == 0)


def test_target_error_reaches_target(room):
    """--target-error: pixels keep sampling until the luminance standard error is below the
    target (relative), unless they reach --max-samples; noisier pixels get more paths."""
    scene = daylum.load(room / "room.rad")
    view = _view()
    img = render(
        scene, view, 12, 10, samples=8, target_error=0.01, max_samples=256, seed=2, workers=1
    )
    lum, se = img.rgb @ LUM, img.rgb_stderr @ LUM
    capped = img.samples >= 4 * 256 // 2  # 4 rays per pixel; the next round would pass 256
    assert (~capped).any() and img.samples.max() > img.samples.min()
    assert np.all((se <= 0.01 * lum * 1.0001) | capped)
    base = render(scene, view, 12, 10, samples=8, seed=2, workers=1)
    assert np.all(img.samples >= base.samples)
    assert np.median(base.rgb_stderr @ LUM / (base.rgb @ LUM)) > 0.01


def test_shipped_electric_office_matches_rpict(radiance, tmp_path):
    """scenes/electric (six panel luminaires, plastic surfaces, slightly specular desks), a
    view down onto the desks with no luminaire in view: mean luminance within 2 % and each of
    3 x 3 regions within 3 daylum standard errors + 6 % of rpict (-ab 3 -aa 0 -ad 1024)."""
    from pathlib import Path

    scene_file = Path(__file__).resolve().parents[2] / "scenes" / "electric" / "electric.rad"
    (tmp_path / "el.oct").write_bytes(radiance("oconv", str(scene_file), text=False))
    opts = [
        "-vtv",
        "-vp",
        "5.5",
        "7.5",
        "1.6",
        "-vd",
        "-0.6",
        "-1",
        "-0.7",
        "-vh",
        "70",
        "-vv",
        "50",
    ]
    pic = radiance(
        "rpict",
        *opts,
        "-x",
        "24",
        "-y",
        "24",
        "-ab",
        "3",
        "-aa",
        "0",
        "-ad",
        "1024",
        "-lw",
        "1e-6",
        "-ps",
        "1",
        "-pj",
        "0",
        "el.oct",
        cwd=tmp_path,
        text=False,
    )
    (tmp_path / "ref.hdr").write_bytes(pic)
    ref = read_picture(tmp_path / "ref.hdr").original() @ LUM
    view = _view(opts)
    w, h, _ = resolution(view, 24, 24)
    img = render(daylum.load(scene_file), view, w, h, samples=96, bounces=3, seed=3)
    lum, se = img.rgb @ LUM, img.rgb_stderr @ LUM
    assert lum.shape == ref.shape
    assert abs(lum.mean() - ref.mean()) <= 0.02 * ref.mean()
    reg_se = np.sqrt(_regions(se**2, 3) / (h // 3 * (w // 3)))
    got, want = _regions(lum, 3), _regions(ref, 3)
    assert np.all(np.abs(got - want) <= 3 * reg_se + 0.06 * want)
