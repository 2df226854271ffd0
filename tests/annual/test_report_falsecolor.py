"""daylum report and daylum falsecolor on a results folder written from a hand-made matrix."""

from __future__ import annotations

import json

import numpy as np
import pytest

from daylum.annual.metrics import annual_metrics
from daylum.annual.output import write_results
from daylum.annual.schedule import occupancy_hours
from daylum.annual.weather import read_weather
from daylum.cli import main

from .helpers import wea_lines, write

# 10 sensors on a 5 x 2 m grid; constant illuminance in every daytime hour (06:00-18:00 in the
# synthetic weather: 4,380 hours, which are also its daylight hours, the half with most DHI)
LUX = np.array([100, 100, 200, 200, 250, 300, 500, 500, 800, 800], dtype=float)
SENSORS = np.array([[x + 0.5, y + 0.5, 0.8, 0, 0, 1] for x in range(5) for y in range(2)])


def _results(tmp_path, stderr_lux=None):
    w = read_weather(write(tmp_path, "site.wea", wea_lines()))
    day = (w.dni + w.dhi) > 0
    ill = np.outer(day, LUX)
    sun = np.zeros_like(ill)
    sun[(w.hour > 10) & (w.hour < 14), 9] = 1500  # 4 h a day on the last sensor
    occ = occupancy_hours("8-18", w)
    se = None if stderr_lux is None else np.outer(day, stderr_lux)
    m = annual_metrics(ill, sun, occ, w, stderr=se)
    return write_results(tmp_path / "res", w, SENSORS, ill, sun, occ, m, {"seed": 1},
                         stderr=se)


def test_leed_option1_by_hand(tmp_path, capsys):
    """Occupied hours 8-18 all lie in daytime: DA300 is 100 % on the 5 sensors with >= 300 lx,
    0 % elsewhere, so sDA300/50% = 50 %: 1 point (>= 40 %), not 2 (55 %). The last sensor has
    1,460 sunlit occupied hours (> 250): ASE1000,250 = 10 %, <= 10 %."""
    res = _results(tmp_path)
    out = tmp_path / "leed.html"
    rc = main(["report", str(res), "--criteria", "leed-v4.1-daylight-option1", "-o", str(out),
               "--no-pictures"])
    assert rc == 0
    err = capsys.readouterr().err
    assert "res: sDA 50.0 %, ASE 10.0 %; one-point: pass, two-points: fail, " \
           "three-points: fail, each-space: fail, ase: pass; best: one-point" in err
    data = json.loads((tmp_path / "leed.json").read_text())
    g = data["grids"][0]
    assert g["figures"]["sDA"] == 50 and g["figures"]["ASE"] == 10
    assert g["best_level"] == "one-point" and data["overall"] == "fail"
    html = out.read_text()
    assert "sDA300/50% &gt;= 40 %" in html and "Test_Town" in html


def test_en17037_annual_by_hand(tmp_path, capsys):
    """In every daylight hour 5 of 10 sensors have >= 300 lx (E_T on 50 %) and all have
    >= 100 lx (E_TM on 95 %): minimum level in 100 % of the daylight hours. Only 4 have
    >= 500 lx and 5 >= 300 lx: medium's E_T and E_TM hold in 0 % of the hours."""
    res = _results(tmp_path)
    rc = main(["report", str(res), "--criteria", "en17037-annual", "-o",
               str(tmp_path / "en.html"), "--no-pictures"])
    assert rc == 0
    assert ("minimum: pass, medium: fail, high: fail, glare-high: not assessed, glare-medium: "
            "not assessed, glare-minimum: not assessed; best: minimum\n"
            in capsys.readouterr().err)  # no view points: no glare figures
    g = json.loads((tmp_path / "en.json").read_text())["grids"][0]
    rules = g["verdicts"][1]["rules"]
    assert rules[0]["value"] == 0 and rules[1]["value"] == 0
    assert [r["value"] for r in g["verdicts"][0]["rules"]] == [100, 100]
    assert g["daylight_hours"] == 4380


def test_marginal_with_standard_errors(tmp_path, capsys):
    """A 60 lx standard error on the 250 and 300 lx sensors: one SE up, 6 sensors reach 300 lx
    (sDA 60 %), one down 4 (40 %): sDA = 50 +- 10 %, within 2 SE of the 40 % limit."""
    se = np.zeros(10)
    se[4:6] = 60
    res = _results(tmp_path, se)
    rc = main(["report", str(res), "--criteria", "leed-v4.1-daylight-option1:one-point", "-o",
               str(tmp_path / "r.html"), "--no-pictures"])
    assert rc == 0
    assert "one-point: marginal; best: none" in capsys.readouterr().err
    g = json.loads((tmp_path / "r.json").read_text())["grids"][0]
    assert g["stderr"]["sDA"] == 10
    assert g["verdicts"][0]["rules"][0]["explanation"].startswith("50.0 % ± 10 %: meets")


def test_report_wrong_pairings(tmp_path, capsys):
    res = _results(tmp_path)
    assert main(["report", str(res), "--criteria", "en17037", "-o",
                 str(tmp_path / "x.html")]) == 2
    assert "annual results need annual criteria" in capsys.readouterr().err
    tsv = tmp_path / "one.tsv"
    tsv.write_text("500\n")
    assert main(["report", str(tsv), "--criteria", "en17037-annual", "-o",
                 str(tmp_path / "x.html")]) == 2
    assert "results folder of 'daylum annual'" in capsys.readouterr().err
    assert not (tmp_path / "x.html").exists()


def test_report_with_pictures(tmp_path):
    res = _results(tmp_path)
    assert main(["report", str(res), "--criteria", "leed-v4.1-daylight-option1", "-o",
                 str(tmp_path / "p.html")]) == 0
    html = (tmp_path / "p.html").read_text()
    assert html.count('src="data:image/png;base64,') == 2  # DA300 and ASE1000_hours


def _png(path):
    import pyvista as pv

    img = pv.read(str(path))
    w, h, _ = img.dimensions
    return np.asarray(img.point_data[img.point_data.keys()[0]]).reshape(h, w, -1)[::-1]


@pytest.mark.parametrize("metric", ["DA300", "ase1000_hours", "UDI>3000"])
def test_falsecolor_metric(tmp_path, metric):
    res = _results(tmp_path)
    out = tmp_path / "m.png"
    rc = main(["falsecolor", "none.rad", "--no-scene", "--values", str(res / "sensors.tsv"),
               "--metric", metric, "-o", str(out), "--size", "300x200"])
    assert rc == 0
    img = _png(out)[:, :, :3]
    assert img.shape == (200, 300, 3)
    if metric == "DA300":
        # DA 0 % on the x < 2.5 m half, 100 % on the other: the map holds both ends of the
        # palette (spectral: deep blue at the bottom, red at the top)
        reds = np.count_nonzero((img[:, :, 0] > 150) & (img[:, :, 2] < 80))
        blues = np.count_nonzero((img[:, :, 2] > 120) & (img[:, :, 0] < 100))
        assert reds > 500 and blues > 500


def test_falsecolor_metric_errors(tmp_path, capsys):
    res = _results(tmp_path)
    rc = main(["falsecolor", "none.rad", "--no-scene", "--values", str(res), "--metric",
               "DA1000", "-o", str(tmp_path / "m.png")])
    assert rc == 2
    assert "no such column; it has DA300, cDA300" in capsys.readouterr().err
    assert not (tmp_path / "m.png").exists()
    rc = main(["falsecolor", "none.rad", "--no-scene", "--values", str(res / "sensors.tsv"),
               "-o", str(tmp_path / "m.png")])
    assert rc == 2 and "choose the column to draw with --metric" in capsys.readouterr().err
