"""daylum report end to end on synthetic results: HTML, JSON, verdicts, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest
from viz.scenes import room_grid, room_points, write_tsv

from daylum.cli import main
from daylum.results.gridvalues import GridValues


def test_report_html_and_json(tmp_path, office_tsv, capsys):
    out = tmp_path / "report.html"
    rc = main(["report", str(office_tsv), "--criteria", "en12464-1:office-writing", "-o",
               str(out), "--no-pictures"])
    assert rc == 0
    data = json.loads((tmp_path / "report.json").read_text())
    g = data["grids"][0]
    assert g["name"] == "office workplane"
    grid = room_grid()
    # a regular grid: every sensor has the same area, so the mean is the plain mean
    assert g["figures"]["mean"]["value"] == pytest.approx(grid.values.mean(), rel=1e-5)
    assert g["figures"]["min"]["value"] == pytest.approx(grid.values.min(), rel=1e-5)
    assert g["figures"]["area_m2"] == pytest.approx(24.0)
    expected_se = np.sqrt(np.sum((0.02 * grid.values) ** 2)) / len(grid.values)
    assert g["figures"]["mean"]["stderr"] == pytest.approx(expected_se, rel=1e-4)
    v = g["verdicts"][0]
    assert v["target"] == "office-writing"
    rules = {r["rule"]: r for r in v["rules"]}
    # mean 628 lx >= 500: pass; U0 = 114 / 628 = 0.18 < 0.6: fail
    assert rules["Em >= 500 lx (maintained, task area)"]["verdict"] == "pass"
    assert rules["U0 >= 0.60"]["verdict"] == "fail"
    assert v["verdict"] == "fail" and data["overall"] == "fail"
    assert g["metadata"]["sky"].startswith("CIE overcast")
    html = out.read_text()
    assert "Offices: writing, typing, reading, data processing" in html
    assert "5.26.2" in html and "bootstrap" in html
    assert "office workplane: office-writing: fail" in capsys.readouterr().err


def test_marginal_verdict_when_error_could_change_it(tmp_path):
    pts = room_points()
    n = len(pts)
    grid = GridValues(np.full(n, 501.0), np.full(n, 10.0), pts)
    f = tmp_path / "near.tsv"
    write_tsv(f, grid)
    out = tmp_path / "r.html"
    assert main(["report", str(f), "--criteria", "en12464-1", "--target", "office-writing",
                 "-o", str(out), "--no-pictures"]) == 0
    v = json.loads((tmp_path / "r.json").read_text())["grids"][0]["verdicts"][0]
    assert v["verdict"] == "marginal"
    mean_rule = v["rules"][0]
    assert mean_rule["verdict"] == "marginal"
    assert "could change the verdict" in mean_rule["explanation"]


def test_levels_df_conversion_and_combined_results(tmp_path, office_tsv):
    out = tmp_path / "e.html"
    assert main(["report", str(office_tsv), "--criteria", "en17037", "-o", str(out),
                 "--no-pictures"]) == 0
    g = json.loads((tmp_path / "e.json").read_text())["grids"][0]
    assert [v["target"] for v in g["verdicts"]] == ["minimum", "medium", "high"]
    # BREEAM wants daylight factors: the metadata's outside_lux (10,000) converts
    assert main(["report", str(office_tsv), "--criteria", "breeam-hea01:office", "-o",
                 str(tmp_path / "b.html"), "--no-pictures"]) == 0
    b = json.loads((tmp_path / "b.json").read_text())["grids"][0]["verdicts"][0]
    assert b["rules"][0]["estimate"]["value"] == pytest.approx(room_grid().values.mean() / 100,
                                                               rel=1e-5)
    # LEED: two results of the same grid judged together
    grid = room_grid()
    later = GridValues(grid.values * 0.4, grid.stderr * 0.4, grid.points)
    f2 = tmp_path / "pm.tsv"
    write_tsv(f2, later)
    assert main(["report", str(office_tsv), str(f2), "--combine", "all", "--criteria",
                 "leed-v4.1-daylight", "-o", str(tmp_path / "l.html"), "--no-pictures"]) == 0
    lg = json.loads((tmp_path / "l.json").read_text())["grids"][0]
    both = (grid.values >= 300) & (grid.values <= 3000) & (later.values >= 300)
    share = lg["verdicts"][0]["rules"][0]["estimate"]["value"]
    assert share == pytest.approx(both.mean())


@pytest.mark.parametrize("args, words", [
    (["--criteria", "en12464-1"], "choose the task area"),
    (["--criteria", "en12464-1:office-writing", "--param", "mf"], "NAME=NUMBER"),
    (["--criteria", "nonsense"], "no criteria file"),
    (["--criteria", "en17037-df"], "--param ev_d"),
])
def test_usage_errors(tmp_path, office_tsv, capsys, args, words):
    rc = main(["report", str(office_tsv), *args, "-o", str(tmp_path / "x.html")])
    assert rc == 2
    assert words in capsys.readouterr().err
    assert not (tmp_path / "x.html").exists()


def test_daylight_factor_results_and_own_criteria(tmp_path):
    """DF results (df column): EN 17037's DF method with E_v,d = 15,000 lx asks D >= 2 % on
    half the plane; a user's JSON criteria file works the same way."""
    pts = room_points()
    df = 0.05 * (pts[:, 0] + 1) ** 2  # 0.08 .. 2.5 %, area share >= 2 %: x >= 5.32 m
    rows = ["x y z dx dy dz df df_stderr"]
    rows += [" ".join(f"{v:g}" for v in (*p, d, 0.01)) for p, d in zip(pts, df)]
    f = tmp_path / "df.tsv"
    f.write_text("\n".join(rows) + "\n")
    assert main(["report", str(f), "--criteria", "en17037-df", "--param", "ev_d=15000", "-o",
                 str(tmp_path / "d.html"), "--no-pictures"]) == 0
    g = json.loads((tmp_path / "d.json").read_text())["grids"][0]
    assert g["unit"] == "%"
    share = g["verdicts"][0]["rules"][0]["estimate"]["value"]
    assert share == pytest.approx(np.mean(df >= 2.0))
    assert g["verdicts"][0]["verdict"] == "fail"
    own = tmp_path / "ours.json"
    own.write_text(json.dumps({"schema": 1, "name": "Ours", "quantity": "daylight_factor",
                               "targets": {"room": {"rules": [
                                   {"figure": "max", "op": ">=", "value": 2.0}]}}}))
    assert main(["report", str(f), "--criteria", str(own), "-o", str(tmp_path / "o.html"),
                 "--no-pictures"]) == 0
    o = json.loads((tmp_path / "o.json").read_text())["grids"][0]["verdicts"][0]
    assert o["verdict"] == "pass" and o["rules"][0]["rule"] == "Dmax >= 2 %"


def test_corridor_line_and_plain_lux_results(tmp_path, capsys):
    """A corridor's centre line of sensors 1 m apart (plain lux, one per line): weights are
    lengths (0.5 + 1 + 1 + 1 + 0.5 ... m), no error estimate, no picture, still judged."""
    pts = np.array([[x, 0.6, 0.0, 0, 0, 1] for x in np.arange(0.5, 10, 1.0)])
    (tmp_path / "c.pts").write_text("".join(" ".join(f"{v:g}" for v in p) + "\n" for p in pts))
    lux = np.full(len(pts), 150.0)
    lux[0] = 90.0
    (tmp_path / "c.lux").write_text("".join(f"{v}\n" for v in lux))
    assert main(["report", str(tmp_path / "c.lux"), "--points", str(tmp_path / "c.pts"),
                 "--criteria", "en12464-1:corridor", "-o", str(tmp_path / "c.html")]) == 0
    g = json.loads((tmp_path / "c.json").read_text())["grids"][0]
    assert g["figures"]["area_m2"] == pytest.approx(10.0)
    assert g["figures"]["mean"]["value"] == pytest.approx((90 + 9 * 150) / 10)
    assert g["figures"]["mean"]["stderr"] is None
    assert g["verdicts"][0]["verdict"] == "pass"  # 144 >= 100, U0 = 90/144 = 0.625 >= 0.4
    assert g["metadata"]["sky"].startswith("not recorded")
    notes = " ".join(g["notes"])
    assert "on a line" in notes and "no standard errors" in notes and "no picture" in notes


def test_combined_results_must_share_sensors(tmp_path, office_tsv, capsys):
    pts = room_points()[:10]
    f = tmp_path / "few.tsv"
    write_tsv(f, GridValues(np.full(10, 500.0), np.full(10, 5.0), pts))
    rc = main(["report", str(office_tsv), str(f), "--combine", "all", "--criteria",
               "leed-v4.1-daylight", "-o", str(tmp_path / "l.html"), "--no-pictures"])
    assert rc == 2 and "other sensors" in capsys.readouterr().err


def test_share_of_area_passing_over_rooms(tmp_path, office_tsv):
    """Two rooms: the side-lit office (24 m^2, fails U0) and a uniform 600 lx room of the same
    size (passes): half the area passes EN 12464-1 office-writing."""
    pts = room_points()
    f = tmp_path / "uniform.tsv"
    write_tsv(f, GridValues(np.full(len(pts), 600.0), np.full(len(pts), 6.0), pts),
              {"grid": "uniform room"})
    assert main(["report", str(office_tsv), str(f), "--criteria", "en12464-1:office-writing",
                 "-o", str(tmp_path / "two.html"), "--no-pictures"]) == 0
    data = json.loads((tmp_path / "two.json").read_text())
    assert [g["verdicts"][0]["verdict"] for g in data["grids"]] == ["fail", "pass"]
    assert data["area_passing"][0]["pass"] == pytest.approx(0.5)
    assert "share of the area passing" in (tmp_path / "two.html").read_text()
