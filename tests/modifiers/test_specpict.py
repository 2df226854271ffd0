"""specpict: spectral patterns from hyperspectral pictures, reduced to RGB.

Closed form: a flat picture of c (one value in every band, after the 8-bit common-exponent
quantisation) with sfunc(v, nm) = v is a flat spectrum, so its colour is (c, c, c) exactly.
Against real rtrace (Radiance 6.0a) on the same files: a glow seen straight on, whose radiance
is the pattern's colour, at points that exercise the picture interpolation, the transform, the
wavelength argument of sfunc and the A1 argument."""

from __future__ import annotations

import numpy as np
import pytest

from daylum.modifiers.specpict import (
    band_weights,
    decode_spectral_picture,
    encode_spectral_picture,
)
from tests.modifiers.helpers import rtrace, write

GLOW = """
sp glow g 0 0 4 1 1 1 0
g polygon p 0 0 12 0 0 0  1.5 0 0  1.5 1.2 0  0 1.2 0
"""


def _picture(h=4, w=6, n=10):
    yy, xx = np.mgrid[0:h, 0:w]
    k = np.arange(n) / (n - 1)
    return 0.2 + 0.6 * (xx[..., None] / (w - 1)) * k + 0.2 * (yy[..., None] / (h - 1)) * (1 - k)


def _trace(tmp_path, scene, rays):
    import daylum.drivers
    import daylum.scene
    (tmp_path / "s.rad").write_text(scene)
    sc = daylum.scene.load(tmp_path / "s.rad")
    return daylum.drivers.radiance(sc, rays[:, :3], rays[:, 3:], samples=1, direct_only=True,
                                 seed=1, workers=1).rgb


def _rays(pts):
    pts = np.asarray(pts, float)
    k = len(pts)
    return np.column_stack([pts, np.ones(k), np.zeros((k, 2)), -np.ones(k)])


def test_specpict_matches_rtrace(tmp_path, radiance):
    (tmp_path / "t.hsr").write_bytes(encode_spectral_picture(_picture(), (760, 588, 480, 400)))
    write(tmp_path, {"f.cal": "sf(v, w) = v * (1 + A1 * (w - 550) / 200);\n"})
    scene = "void specpict sp 7 sf t.hsr f.cal Px Py -s 1.2 0 1 0.5\n" + GLOW
    rays = _rays([[.1, .1], [.7, .3], [1.3, 1.1], [.5, .9], [1.45, .05]])
    got = _trace(tmp_path, scene, rays)
    (tmp_path / "s.rad").write_text(scene)
    ref = rtrace(radiance, tmp_path, "s.rad", rays)
    assert np.allclose(got, ref, rtol=0.02), (got, ref)
    # the picture varies over (u, v): the points really differ
    assert np.ptp(ref[:, 0]) > 0.1


def test_flat_picture_is_grey_and_rtrace_reads_our_file(tmp_path, radiance):
    vals = np.full((3, 9, 8), 0.37)
    data = encode_spectral_picture(vals, (780, 588, 480, 380))
    pic = decode_spectral_picture(data)
    c = pic.values[0, 0, 0]
    assert abs(c - 0.37) < 0.37 / 128 and np.all(pic.values == c)
    assert np.allclose(pic.wavelengths, 780 - 50 * (np.arange(8) + 0.5))
    (tmp_path / "t.hsr").write_bytes(data)
    write(tmp_path, {"f.cal": "sf(v, w) = v;\n"})
    scene = "void specpict sp 5 sf t.hsr f.cal Px Py 0 0\n" + GLOW
    rays = _rays([[.3, .3], [1.2, .8]])
    got = _trace(tmp_path, scene, rays)
    assert np.allclose(got, c, rtol=2e-3), (got, c)
    ref = rtrace(radiance, tmp_path, "s.rad", rays)
    assert np.allclose(ref, c, rtol=5e-3), (ref, c)


def test_reader_orientation_and_band_weights():
    vals = _picture(3, 5, 4)
    flat = encode_spectral_picture(vals)
    head, _, body = flat.partition(b"-Y 3 +X 5\n")
    px = np.frombuffer(body, np.uint8).reshape(3, 5, 5)
    # the same pixels stored bottom row first (+Y) decode to the same top-first picture
    up = head + b"+Y 3 +X 5\n" + px[::-1].tobytes()
    a, b = decode_spectral_picture(flat).values, decode_spectral_picture(up).values
    assert np.array_equal(a, b)
    assert np.allclose(a, vals, rtol=1 / 100)
    w = band_weights(780.0, 380.0, 4)
    assert np.allclose(w.sum(axis=0), 1.0, atol=2e-3)     # flat spectrum -> white


@pytest.mark.parametrize("header, words", [
    (b"#?RADIANCE\nNCOMP=6\nFORMAT=Radiance_spectra\n\n-Y 2 +X 2\n", "WAVELENGTH_SPLITS"),
    (b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n", "not a hyperspectral"),
])
def test_bad_picture_names_primitive(tmp_path, header, words):
    import daylum.scene
    from daylum.errors import SceneError
    from daylum.trace.integrator import Context

    (tmp_path / "t.hsr").write_bytes(header + bytes(4 * 7))
    write(tmp_path, {"f.cal": "sf(v, w) = v;\n",
                     "s.rad": "# a comment\nvoid specpict sp 5 sf t.hsr f.cal Px Py 0 0\n" + GLOW})
    sc = daylum.scene.load(tmp_path / "s.rad")
    with pytest.raises(SceneError) as ei:
        Context(sc)
    msg = str(ei.value)
    assert "s.rad:2" in msg and "specpict 'sp'" in msg and words in msg, msg


def test_too_few_arguments_named_at_load(tmp_path):
    import daylum.scene
    from daylum.errors import SceneError

    write(tmp_path, {"s.rad": "void specpict sp 4 sf t.hsr f.cal Px 0 0\n" + GLOW})
    with pytest.raises(SceneError) as ei:
        daylum.scene.load(tmp_path / "s.rad")
    assert "s.rad:1" in str(ei.value), str(ei.value)


def test_reads_rtrace_spectral_output_and_uses_it(tmp_path, radiance):
    """rtrace -co+ -fac writes a hyperspectral picture of a spectrally varying glow; daylum
    reads the same values rtrace prints with -faa (to the 8-bit quantisation), then a
    specpict on that picture matches rtrace looking at it."""
    scene = """void specfunc sf 2 s f.cal 0 2 380 780
sf glow g 0 0 4 1 1 1 0
g polygon p 0 0 12 0 0 0  1 0 0  1 1 0  0 1 0
"""
    write(tmp_path, {"r.rad": scene, "f.cal": "s(w) = .2 + .6 * (w - 380) / 400 * Px;\n"
                     "sf2(v, w) = v;\n"})
    oct_ = radiance("oconv", "r.rad", cwd=tmp_path, text=False)
    (tmp_path / "r.oct").write_bytes(oct_)
    w, h = 12, 8
    xs = (np.arange(w) + .5) / w
    ys = (np.arange(h)[::-1] + .5) / h
    rays = "".join(f"{x} {y} 1 0 0 -1\n" for y in ys for x in xs)
    opts = ["-h+", "-cs", "8", "-co+", "-ab", "0", "-x", str(w), "-y", str(h)]
    pic = radiance("rtrace", *opts, "-fac", "r.oct", input=rays.encode(), cwd=tmp_path,
                   text=False)
    (tmp_path / "t.hsr").write_bytes(pic)
    txt = radiance("rtrace", "-h", "-cs", "8", "-co+", "-ab", "0", "-faa", "r.oct", input=rays,
                   cwd=tmp_path)
    ref = np.array(txt.split(), float).reshape(h, w, 8)
    got = decode_spectral_picture(pic).values
    assert got.shape == (h, w, 8)
    assert np.allclose(got, ref, rtol=1 / 64, atol=1e-3), np.abs(got - ref).max()
    assert np.ptp(got[..., 0]) > 0.2                     # varies along x, long bands
    scene2 = "void specpict sp 5 sf2 t.hsr f.cal Px Py 0 0\n" + GLOW
    rays2 = _rays([[.2, .3], [1.1, .6]])
    got2 = _trace(tmp_path, scene2, rays2)
    ref2 = rtrace(radiance, tmp_path, "s.rad", rays2)
    assert np.allclose(got2, ref2, rtol=0.02), (got2, ref2)
