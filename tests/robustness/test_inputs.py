"""Pictures of one row or column, 'daylum check' reading what a trace reads, reports, error
estimates and option values (issue 16, points 9 to 13)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from daylum.picture import write_picture

from .conftest import POINTS, ROOM, assert_clean, assert_error, daylum

# --------------------------------------------------------------------------- pictures

PICT = ("void colorpict cp 7 red green blue p.hdr uv.cal u v 0 0\n"
        + ROOM.replace("void plastic white 0 0 5 .7 .7 .7", "cp plastic white 0 0 5 .7 .7 .7"))


@pytest.mark.parametrize("shape", [(1, 1), (1, 7), (7, 1)])
def test_pictures_of_one_row_or_column(tmp_path, shape):
    """A constant picture of 0.5 on a 0.7 floor lights the room as a 0.35 floor does."""
    write_picture(tmp_path / "p.hdr", np.full((*shape, 3), 0.5))
    (tmp_path / "uv.cal").write_text("u = (Px + 2) / 4; v = (Py + 2) / 4;\n")
    (tmp_path / "s.rad").write_text(PICT)
    (tmp_path / "plain.rad").write_text(ROOM.replace(".7 .7 .7", ".35 .35 .35"))
    (tmp_path / "up.pts").write_text("0 0 2 0 0 -1\n0.7 0.3 1 0 0 -1\n")
    a = daylum("grid", "s.rad", "-p", "up.pts", "-q", "-f", "tsv", cwd=tmp_path)
    b = daylum("grid", "plain.rad", "-p", "up.pts", "-q", "-f", "tsv", cwd=tmp_path)
    assert_clean(a, (0,))
    rows_a = [ln.split("\t") for ln in a.stdout.splitlines() if ln[:1].isdigit()]
    rows_b = [ln.split("\t") for ln in b.stdout.splitlines() if ln[:1].isdigit()]
    for ra, rb in zip(rows_a, rows_b):
        va, sa, vb, sb = float(ra[6]), float(ra[7]), float(rb[6]), float(rb[7])
        assert va > 0
        assert abs(va - vb) <= 4 * np.hypot(sa, sb) + 1e-9 * vb


def test_picture_without_pixels(tmp_path):
    (tmp_path / "p.hdr").write_bytes(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 0\n")
    (tmp_path / "uv.cal").write_text("u = Px; v = Py;\n")
    (tmp_path / "s.rad").write_text(PICT)
    (tmp_path / "s.pts").write_text(POINTS)
    assert_error(daylum("grid", "s.rad", "-p", "s.pts", cwd=tmp_path), "p.hdr", "no pixels")


# --------------------------------------------------------------------------- check

USED = "{m} plastic w 0 0 5 .5 .5 .5 0 0\nw polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n"


@pytest.mark.parametrize("files, scene, where", [
    ({"bad.cal": "f = 1 + ;\n"}, "void brightfunc bf 2 f bad.cal 0 0\n" + USED.format(m="bf"),
     "bad.cal:1"),
    ({"d.dat": "\x02garbage\n"}, "void brightdata bd 4 noneg d.dat . Px\n0\n0\n"
     + USED.format(m="bd"), "d.dat:1"),
    ({"p.hdr": "#?RADIANCE\ngarbage\n"}, "void colorpict cp 7 red green blue p.hdr . Px Py\n"
     "0\n0\n" + USED.format(m="cp"), "p.hdr"),
    ({"m.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"}, "void plastic w 0 0 5 .5 .5 .5 0 0\n"
     "w mesh m 1 m.obj\n0\n0\n", "m.obj"),
    ({}, "void light l 0 0 3 1 1 1\nl source s 0 0 4 0 0 0 1\n", "s.rad:2"),
])
def test_check_reads_what_a_trace_reads(tmp_path, files, scene, where):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    (tmp_path / "s.rad").write_text(scene)
    assert_error(daylum("check", "s.rad", cwd=tmp_path), where)


def test_check_warns_of_degenerate_quadrics(tmp_path):
    (tmp_path / "s.rad").write_text("void plastic w 0 0 5 .5 .5 .5 0 0\n"
                                    "w ring r 0 0 8 0 0 0 0 0 0 0 1\n"
                                    "w cone c 0 0 8 0 0 0 0 0 0 1 1\n")
    proc = daylum("check", "s.rad", cwd=tmp_path)
    assert_clean(proc, (0,))
    assert "s.rad:2: ring 'r'" in proc.stdout and "s.rad:3: cone 'c'" in proc.stdout


# --------------------------------------------------------------------------- reports

@pytest.mark.parametrize("name", ["it's.rad", "my room.rad"])
def test_scene_metadata_quoted_and_read_back(tmp_path, name):
    from daylum.commands.report import _scene_names
    from daylum.results.gridvalues import load_grid

    (tmp_path / name).write_text(ROOM)
    (tmp_path / "s.pts").write_text("0 0 0.8 0 0 1\n1 0 0.8 0 0 1\n0 1 0.8 0 0 1\n")
    assert_clean(daylum("grid", name, "-p", "s.pts", "-f", "tsv", "-o", "r.tsv", "-q",
                        cwd=tmp_path), (0,))
    meta = load_grid(tmp_path / "r.tsv").meta
    assert _scene_names(meta["scene"]) == [name]
    if "'" in name:  # reading the quote crashed the report (the picture draws the scene)
        assert_clean(daylum("report", "r.tsv", "--criteria", "en17037", "-o", "r.html",
                            cwd=tmp_path), (0,))


def test_report_json_is_strict(tmp_path):
    (tmp_path / "r.lux").write_text("0\n0\n0\n")
    assert_clean(daylum("report", "r.lux", "--criteria", "en17037", "-o", "r.html",
                        "--no-pictures", cwd=tmp_path), (0,))

    def refuse(word):
        raise AssertionError(f"bare {word} in JSON")

    json.loads((tmp_path / "r.json").read_text(), parse_constant=refuse)


def test_negative_lux_refused_with_its_line(tmp_path):
    (tmp_path / "r.lux").write_text("100\n-5\n20\n")
    assert_error(daylum("report", "r.lux", "--criteria", "en17037", "-o", "r.html",
                        cwd=tmp_path), "r.lux:2", "negative")


# --------------------------------------------------------------------------- estimates

def test_unsampled_glow_gives_a_bound_not_zero(tmp_path):
    """A sphere glow of radius r = 0.01 m and radiance 1000 W/sr/m2 at d = 1.7 m above a
    sensor gives E = L * pi r^2 / d^2 = 0.109 W/m2 = 19.5 lux (white light, 179 lm/W); no
    path of 1024 finds it, so the reported error must cover 19.5 lux, with a warning."""
    (tmp_path / "s.rad").write_text("void glow g 0 0 4 1000 1000 1000 0\n"
                                    "g sphere gs 0 0 4 0 0 1.7 0.01\n")
    (tmp_path / "s.pts").write_text("0 0 0 0 0 1\n")
    proc = daylum("grid", "s.rad", "-p", "s.pts", "-f", "tsv", "--target-error", "0",
                  cwd=tmp_path)
    assert_clean(proc, (0,))
    row = proc.stdout.splitlines()[-1].split("\t")
    e_true = 179 * 1000 * np.pi * 0.01 ** 2 / 1.7 ** 2
    assert float(row[6]) + float(row[7]) >= e_true
    assert "maxrad 0" in proc.stderr and "warning" in proc.stderr


# --------------------------------------------------------------------------- options

@pytest.mark.parametrize("cmd, words", [
    (["sky", "3", "21", "12", "-a", "nan"], "-a"),
    (["sky", "-ang", "nan", "10"], "-ang"),
    (["sky", "3", "21", "12", "--horizontal-lux", "nan"], "--horizontal-lux"),
    (["sky", "--perez", "3", "21", "12", "-W", "nan", "nan"], "-W"),
    (["sky", "3", "21", "12", "-a", "91"], "latitude"),
    (["sky", "3", "21", "25:99"], "25:99"),
    (["grid", "room.rad", "-p", "room.pts", "--daylight-factor", "--ground-reflectance", "-1"],
     "--ground-reflectance"),
    (["grid", "room.rad", "-p", "room.pts", "--samples", "99999999999999999999999"],
     "--samples"),
    (["image", "room.rad", "-vp", "nan", "0", "0", "-o", "x.hdr"], "-vp"),
    (["image", "room.rad", "-vp", "0", "0", "1", "-pa", "nan", "-o", "x.hdr"], "-pa"),
])
def test_bad_option_values(room, cmd, words):
    proc = daylum(*cmd, cwd=room)
    assert_error(proc, words)
    assert "nan" not in proc.stdout


def test_exec_timeout_variable(room):
    (room / "s.rad").write_text("!echo void plastic x 0 0 5 1 1 1 0 0\n")
    assert_error(daylum("check", "s.rad", "--allow-exec", cwd=room,
                        extra_env={"DAYLUM_EXEC_TIMEOUT": "abc"}), "DAYLUM_EXEC_TIMEOUT")


@pytest.mark.parametrize("word", ["1_0", "\u0663", "\uff11"])
def test_numbers_are_plain_ascii(tmp_path, word):
    """Python reads '1_0' as 10 and Arabic-Indic or full-width digits as digits; Radiance's
    atof reads 1 and 0: daylum refuses both, with the line."""
    (tmp_path / "s.rad").write_text(f"void plastic w 0 0 5 .7 .7 {word} 0 0\n")
    assert_error(daylum("check", "s.rad", cwd=tmp_path), "s.rad:1", word)
    (tmp_path / "p.pts").write_text(f"0 0 {word} 0 0 1\n")
    (tmp_path / "r.rad").write_text(ROOM)
    assert_error(daylum("grid", "r.rad", "-p", "p.pts", cwd=tmp_path), "p.pts:1")


def test_non_scene_file_is_not_echoed(tmp_path):
    (tmp_path / "secrets").write_text("root:x:0:0:TOPSECRET:/root:/bin/bash\n"
                                      "daemon:x:1:1:ALSOSECRET:/usr/sbin\n"
                                      "bin:x:2:2:bin:/bin:/usr/sbin/nologin\n")
    (tmp_path / "s.rad").write_text("!xform secrets\n")
    err = assert_error(daylum("check", "s.rad", cwd=tmp_path), "secrets:1", "not scene text")
    assert "SECRET" not in err


def test_long_words_are_quoted_short(tmp_path):
    (tmp_path / "s.rad").write_text("void plastic w 0 0 5 " + "9" * 5000 + "x 1 1 0 0\n")
    err = assert_error(daylum("check", "s.rad", cwd=tmp_path), "s.rad:1")
    assert len(err) < 300


def test_calc_unterminated_comment(tmp_path):
    proc = daylum("calc", cwd=tmp_path, input="x = 1 { never closed\nx\n")
    assert_error(proc, "<stdin>:1", "'{'")
