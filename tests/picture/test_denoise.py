"""The denoised PNG preview (daylum image --png --denoise): smoother where the picture is
noisy, the HDR picture untouched, and clear errors when it cannot be made."""

from __future__ import annotations

import numpy as np
import pytest

SCENE = """void glow sky 0 0 4 1 1 1 0
sky source dome 0 0 4 0 0 1 180
void plastic grey 0 0 5 .5 .5 .5 0 0
grey polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0
void plastic white 0 0 5 .8 .8 .8 0 0
white polygon wall 0 0 12 -5 2 0 5 2 0 5 2 3 -5 2 3
"""


def test_denoise_removes_most_of_the_noise_of_a_smooth_picture():
    pytest.importorskip("pyoidn")
    from daylum.picture.denoise import denoise

    rng = np.random.default_rng(1)
    clean = np.tile(np.linspace(0.05, 2.0, 96)[None, :, None], (64, 1, 3)).astype(np.float32)
    noisy = (clean * rng.gamma(4.0, 0.25, clean.shape)).astype(np.float32)
    noisy[0, 0] = np.nan  # a bad pixel does not spread
    out = denoise(noisy)
    assert out.shape == clean.shape and out.dtype == np.float32 and np.all(np.isfinite(out))
    err_in = np.sqrt(np.nanmean((noisy - clean) ** 2))
    err_out = np.sqrt(np.mean((out - clean) ** 2))
    assert err_out < err_in / 4, (err_in, err_out)


def test_cli_denoises_the_png_only(tmp_path):
    pytest.importorskip("pyoidn")
    from daylum.cli import main
    from daylum.picture import read_picture

    scene = tmp_path / "room.rad"
    scene.write_text(SCENE)
    args = [str(scene), "-vp", "0", "-2", "1", "-vd", "0", "1", "-0.3", "-vh", "60", "-vv",
            "45", "-x", "64", "-y", "48", "--samples", "1", "--pixel-rays", "1", "--cache",
            "off", "-w", "1"]
    hdr_a, png_a = tmp_path / "a.hdr", tmp_path / "a.png"
    hdr_b, png_b = tmp_path / "b.hdr", tmp_path / "b.png"
    assert main(["image", *args, "-o", str(hdr_a), "--png", str(png_a)]) == 0
    assert main(["image", *args, "-o", str(hdr_b), "--png", str(png_b), "--denoise"]) == 0
    assert np.array_equal(read_picture(hdr_a).rgb, read_picture(hdr_b).rgb)

    from PIL import Image

    a = np.asarray(Image.open(png_a), float)[..., 1]
    b = np.asarray(Image.open(png_b), float)[..., 1]
    # pixel-to-pixel noise on the floor (the lower rows): smaller in the denoised preview
    assert np.std(np.diff(b[32:], axis=1)) < 0.5 * np.std(np.diff(a[32:], axis=1))


def test_denoise_without_png_is_a_usage_error(tmp_path, capsys):
    from daylum.cli import main

    scene = tmp_path / "room.rad"
    scene.write_text(SCENE)
    out = tmp_path / "x.hdr"
    assert main(["image", str(scene), "-o", str(out), "--denoise", "-x", "8", "-y", "8"]) == 2
    assert "--denoise applies to the PNG preview" in capsys.readouterr().err
    assert not out.exists()


def test_missing_pyoidn_is_said_before_tracing(tmp_path, capsys, monkeypatch):
    import sys

    from daylum.cli import main

    monkeypatch.setitem(sys.modules, "pyoidn", None)  # as if not installed
    scene = tmp_path / "room.rad"
    scene.write_text(SCENE)
    out, png = tmp_path / "x.hdr", tmp_path / "x.png"
    assert main(["image", str(scene), "-o", str(out), "--png", str(png), "--denoise"]) == 2
    assert "pip install 'daylum[denoise]'" in capsys.readouterr().err
    assert not out.exists() and not png.exists()
