"""`daylum glare` through the command line: pictures, rendered views, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from daylum.cli import main
from daylum.picture import write_picture

FISHEYE = "-vta -vp 0 0 1.2 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180"


def _uniform(tmp_path, view=FISHEYE, lum=1000.0, size=64):
    pic = tmp_path / "view.hdr"
    write_picture(pic, np.full((size, size, 3), lum / 179.0, dtype=np.float32), view=view)
    return pic


def test_report_and_json(tmp_path, capsys):
    """A uniform 1,000 cd/m2 field: Ev = pi * 1000 lux, no source, DGP from Ev alone."""
    pic = _uniform(tmp_path)
    assert main(["glare", str(pic)]) == 0
    out = capsys.readouterr().out
    assert "DGP" in out and "UGR" in out and "sources  0" in out
    assert main(["glare", str(pic), "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["ev"] == pytest.approx(np.pi * 1000, rel=0.01)
    assert doc["dgp"] == pytest.approx(5.87e-5 * doc["ev"] + 0.16, abs=1e-9)
    assert doc["sources"] == [] and doc["view"].startswith("-vta")
    out_file = tmp_path / "glare.json"
    assert main(["glare", str(pic), "--format", "json", "-o", str(out_file)]) == 0
    assert json.loads(out_file.read_text())["dgp"] == doc["dgp"]


def test_check_picture_colours_the_sources(tmp_path):
    from daylum.picture import read_picture

    size = 64
    rgb = np.full((size, size, 3), 100 / 179.0, dtype=np.float32)
    rgb[20:26, 30:36] = 30000 / 179.0
    pic = tmp_path / "src.hdr"
    write_picture(pic, rgb, view=FISHEYE)
    check = tmp_path / "check.hdr"
    assert main(["glare", str(pic), "-c", str(check)]) == 0
    out = read_picture(check).rgb
    assert out[22, 32, 1] < 0.01 * out[22, 32, 0]  # the first source is red
    lum = out @ np.array([0.265, 0.670, 0.065]) * 179
    assert lum[22, 32] == pytest.approx(30000, rel=0.02)  # luminance kept


@pytest.mark.parametrize(
    "view, words",
    [("", "no VIEW= line"), ("-vtv -vp 0 0 1 -vd 0 1 0", "needs a fisheye")],
)
def test_pictures_that_are_not_fisheyes_are_errors(tmp_path, capsys, view, words):
    pic = _uniform(tmp_path, view=view)
    assert main(["glare", str(pic)]) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and err.count("\n") == 0 and str(pic) in err


def test_view_options_replace_the_header_view(tmp_path, capsys):
    pic = _uniform(tmp_path, view="")
    assert main(["glare", str(pic), "-vta", "-vh", "180", "-vv", "180", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["ev"] > 3000


def test_render_a_scene(tmp_path, capsys):
    """Scene files: the fisheye is rendered (-vta 180) and evaluated; --picture keeps it."""
    scene = tmp_path / "box.rad"
    scene.write_text(
        "void glow white 0 0 4 2 2 2 0\n"
        "white source sky 0 0 4 0 0 1 360\n"
    )
    kept = tmp_path / "fish.hdr"
    args = ["glare", str(scene), "-vp", "0", "0", "0", "-vd", "0", "1", "0", "--size", "24",
            "--samples", "1", "--aa", "1", "--workers", "1", "--picture", str(kept),
            "--format", "json"]
    assert main(args) == 0
    doc = json.loads(capsys.readouterr().out)
    # uniform glow 2 W/sr/m2 all round: L = 358 cd/m2, Ev = pi L
    assert doc["ev"] == pytest.approx(np.pi * 2 * 179, rel=0.01)
    from daylum.picture import read_picture

    assert read_picture(kept).view.startswith("-vta")


def test_render_needs_a_view_point(tmp_path, capsys):
    scene = tmp_path / "box.rad"
    scene.write_text("void glow white 0 0 4 2 2 2 0\nwhite source sky 0 0 4 0 0 1 360\n")
    assert main(["glare", str(scene)]) == 2
    assert "-vp" in capsys.readouterr().err
    assert main(["glare", str(scene), "-vp", "0", "0", "0", "-vtv"]) == 2
    assert "fisheye" in capsys.readouterr().err


def test_rendering_options_are_the_shared_table():
    """The rendering options are those of daylum image (the shared tracing table): Radiance's
    names where they mean the same, --aa the old name of --pixel-rays, and the settings reach
    the tracer as tracing_settings gives them."""
    import argparse

    from daylum.commands import glare
    from daylum.commands.options import tracing_settings

    p = argparse.ArgumentParser(prog="daylum glare")
    glare.add_arguments(p)
    a = p.parse_args(["room.rad", "-vp", "1", "1", "1", "-ab", "3", "-n", "2", "-s", "8",
                      "--aa", "1", "-aa", "0.1", "--cache", "off", "--seed", "5"])
    assert a.aa == 1
    assert tracing_settings(a) == {"bounces": 3, "workers": 2, "samples": 8, "seed": 5,
                                   "cache": "off", "cache_accuracy": 0.1}
    assert p.parse_args(["room.rad", "--pixel-rays", "3"]).aa == 3
    with pytest.raises(SystemExit):
        p.parse_args(["room.rad", "-ad", "512"])  # a Radiance option daylum does not use
