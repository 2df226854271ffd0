"""daylum falsecolor through the CLI: the shipped office scene, pictures, errors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from daylum.cli import main

ROOT = Path(__file__).resolve().parents[2]
OFFICE = ROOT / "scenes" / "office" / "office.rad"
POINTS = ROOT / "sensors" / "office.pts"


def _read_png(path):
    import pyvista as pv

    img = pv.read(str(path))
    w, h, _ = img.dimensions
    return np.asarray(img.point_data[img.point_data.keys()[0]]).reshape(h, w, -1)[::-1]


def _office_values(tmp_path) -> Path:
    """Lux falling off from the window wall y = 0 of the office, one value per line."""
    pts = np.loadtxt(POINTS)
    lux = 3000 * np.exp(-pts[:, 1] / 1.2) + 80
    f = tmp_path / "office.lux"
    f.write_text("".join(f"{v:.2f}\n" for v in lux))
    return f


def test_office_plan_over_the_real_scene(tmp_path, reference):
    out = tmp_path / "plan.png"
    rc = main(["falsecolor", str(OFFICE), "--points", str(POINTS), "--values",
               str(_office_values(tmp_path)), "-o", str(out), "--size", "400x300", "-s", "3000",
               "-n", "6"])
    assert rc == 0
    img = _read_png(out)[:, :, :3]
    assert img.shape == (300, 400, 3)
    reference("cli_office_plan", img)
    # the window is drawn (blue section line) and so are the cut walls (dark lines)
    blue = np.all(np.abs(img.astype(int) - [0x5a, 0xa0, 0xe6]) <= 25, axis=-1)
    dark = np.all(img < 60, axis=-1)
    assert blue.sum() > 30 and dark.sum() > 200


def test_office_3d_view_from_tsv(tmp_path, reference):
    pts = np.loadtxt(POINTS)
    lux = 3000 * np.exp(-pts[:, 1] / 1.2) + 80
    tsv = tmp_path / "office.tsv"
    rows = ["x\ty\tz\tdx\tdy\tdz\tlux\tlux_stderr\tR\tG\tB"]
    rows += ["\t".join(f"{v:g}" for v in (*p, e, 0.01 * e, e / 179, e / 179, e / 179))
             for p, e in zip(pts, lux)]
    tsv.write_text("\n".join(rows) + "\n")
    out = tmp_path / "v3d.png"
    rc = main(["falsecolor", str(OFFICE), "--values", str(tsv), "-o", str(out), "--view", "3d",
               "--size", "400x300", "-log", "2", "-s", "3000", "--contours", "100,300,1000"])
    assert rc == 0
    reference("cli_office_3d", _read_png(out)[:, :, :3])


def test_picture_falsecolor_cli(tmp_path):
    from daylum.picture import write_picture

    rgb = np.ones((60, 90, 3), np.float32) * (500 / 179)
    hdr = tmp_path / "view.hdr"
    write_picture(str(hdr), rgb)
    out = tmp_path / "fc.png"
    assert main(["falsecolor", str(hdr), "-o", str(out), "-s", "1000", "-n", "5"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    img = _read_png(out)[:, :, :3]
    assert img.shape[0] == 300  # 60 rows drawn 5 times larger
    from daylum.viz.palette import Scale

    want = Scale(top=1000, steps=5).colours(np.array([500.0]))[0] * 255
    assert np.all(np.abs(img[150, 200].astype(float) - want) <= 4)


@pytest.mark.parametrize("extra, words", [
    (["--size", "big"], "--size must look like"),
    (["-s", "bright"], "-s must be a number"),
    (["--contours", "1,x"], "--contours must be numbers"),
    (["--palette", "pink"], "unknown palette"),
])
def test_option_errors(tmp_path, capsys, extra, words):
    rc = main(["falsecolor", str(OFFICE), "--points", str(POINTS), "--values",
               str(_office_values(tmp_path)), "-o", str(tmp_path / "x.png"), "--no-scene",
               *extra])
    assert rc == 2
    assert words in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()


def test_interactive_without_display_is_a_clear_error(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    rc = main(["falsecolor", str(OFFICE), "--points", str(POINTS), "--values",
               str(_office_values(tmp_path)), "--interactive", "--no-scene"])
    assert rc == 2
    assert "needs a display" in capsys.readouterr().err


def test_missing_inputs(tmp_path, capsys):
    assert main(["falsecolor", str(OFFICE), "-o", str(tmp_path / "a.png")]) == 2
    assert "give --values" in capsys.readouterr().err
    assert main(["falsecolor", str(OFFICE), "--values", str(_office_values(tmp_path)),
                 "-o", str(tmp_path / "a.png")]) == 2
    assert "no sensor positions" in capsys.readouterr().err
    assert main(["falsecolor", str(OFFICE), "--values", "x", "-o", "a.jpg"]) == 2
    assert "PNG" in capsys.readouterr().err


def test_commands_do_not_import_pyvista():
    """pyvista is loaded only when a picture is drawn, never by 'import daylum' or --help."""
    code = ("import sys, daylum, daylum.cli, daylum.commands.falsecolor, "
            "daylum.commands.report, daylum.results.gridvalues, daylum.report.stats; "
            "print('pyvista' in sys.modules or 'vtk' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "False"


def test_missing_picture_is_named(tmp_path, capsys):
    assert main(["falsecolor", str(tmp_path / "none.hdr"), "-o", str(tmp_path / "a.png")]) == 2
    err = capsys.readouterr().err
    assert "none.hdr" in err and "cannot read picture" in err
