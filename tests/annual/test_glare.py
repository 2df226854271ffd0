"""Annual glare (``daylum annual --views``): simplified DGP, EN 17037 glare classes, errors.

Closed forms on hand-made hourly illuminances, the command end to end on a small room, the
report, and one view against real Radiance (rtrace -I under the hour's gendaylit sky, through
the same formula).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from daylum.annual.glare import (
    DGPS_INTERCEPT,
    DGPS_SLOPE,
    EN17037_GLARE,
    annual_glare,
    dgps,
    dgps_stderr,
    ev_limit,
)
from daylum.cli import main
from tests.annual.helpers import epw_lines, write
from tests.annual.test_coefficients import room, weather

VIEWS = np.array([[2, 2, 1.2, 0, -1, 0], [2, 1, 1.2, 1, 0, 0]], float)


def test_dgps_closed_form():
    """Wienold (2009): DGPs = 6.22e-5 Ev + 0.184; 0.35 / 0.40 / 0.45 at 2,669 / 3,473 /
    4,277 lux; held at 1 (a probability) from 13,119 lux."""
    assert (DGPS_SLOPE, DGPS_INTERCEPT) == (6.22e-5, 0.184)
    assert dgps([0.0, 1000.0, 5000.0]) == pytest.approx([0.184, 0.2462, 0.495])
    assert [round(ev_limit(t), 1) for _, t, _ in EN17037_GLARE] == [2668.8, 3472.7, 4276.5]
    assert dgps(ev_limit(0.40)) == pytest.approx(0.40)
    assert dgps(20000.0) == 1.0 and dgps(13000.0) < 1.0
    assert dgps_stderr([1000.0, 20000.0], [100.0, 100.0]) == pytest.approx([6.22e-3, 0.0])


def _hours(counts, n=1000):
    """Ev (n,) with counts[lux] hours at each lux, the rest 0."""
    ev = np.zeros(n)
    i = 0
    for lux, k in counts.items():
        ev[i:i + k] = lux
        i += k
    return ev


def test_exceedance_and_classes_by_hand():
    """1,000 occupied hours (and 1,000 unoccupied ones that must not count). View 0: 30 hours
    at 3,000 lx (DGPs 0.37) and 20 at 4,000 (0.43): 5 % above 0.35, 2 % above 0.40, 0 % above
    0.45: high (5 % is "at most 5 %"). View 1: 80 hours at 5,000 lx: 8 % above every limit:
    no class. The space takes the worst view: none."""
    e0 = _hours({3000.0: 30, 4000.0: 20})
    e1 = _hours({5000.0: 80})
    ev = np.vstack([np.column_stack([e0, e1]), np.full((1000, 2), 9000.0)])
    occ = np.r_[np.ones(1000, bool), np.zeros(1000, bool)]
    sun = np.zeros_like(ev)
    sun[:7, 1] = 800.0  # the sun in view 1's hemisphere in 7 occupied hours
    sun[1500, 0] = 800.0  # and in an unoccupied one of view 0
    g = annual_glare(ev, sun, occ, VIEWS)
    assert g.columns["DGP>0.35"] == pytest.approx([5.0, 8.0])
    assert g.columns["DGP>0.40"] == pytest.approx([2.0, 8.0])
    assert g.columns["DGP>0.45"] == pytest.approx([0.0, 8.0])
    assert g.columns["glare_level"].tolist() == [3, 0]
    assert g.columns["sun_in_view_hours"].tolist() == [0, 7]
    assert g.columns["DGPs_max"] == pytest.approx([dgps(4000.0), dgps(5000.0)])
    assert g.level == "none" and g.columns_se is None
    assert g.classes["high"]["worst_exceedance"] == 8.0 and g.classes["high"]["worst_view"] == 1
    assert g.grid == {"glare_high_exceedance": 8.0, "glare_medium_exceedance": 8.0,
                      "glare_minimum_exceedance": 8.0}
    assert annual_glare(ev[:, :1], sun[:, :1], occ, VIEWS[:1]).level == "high"


def test_exceedance_error_is_half_the_hours_within_one_stderr():
    """sigma = 100 lx everywhere: 40 hours at 2,600 lx (DGPs 0.3457, 69 lx under the 0.35
    limit) cross it one sigma up, 60 at 2,700 lx (31 lx over) fall back one sigma down; the
    rest (0 and 5,000 lx) never move across. Up: 40 + 60 + 10 = 110 hours, down: 10, so the
    exceedance is 7.0 % +- (11.0 - 1.0) / 2 = 5.0 %, and the class is marginal (within 2 SE
    of 5 %)."""
    ev = _hours({2600.0: 40, 2700.0: 60, 5000.0: 10})[:, None]
    se = np.full_like(ev, 100.0)
    occ = np.ones(len(ev), bool)
    g = annual_glare(ev, np.zeros_like(ev), occ, VIEWS[:1], stderr=se)
    assert g.columns["DGP>0.35"][0] == pytest.approx(7.0)
    assert g.columns_se["DGP>0.35"][0] == pytest.approx(5.0)
    high = g.classes["high"]
    assert high["worst_exceedance_stderr"] == pytest.approx(5.0) and high["marginal"]
    assert not high["met"] and g.grid_se["glare_high_exceedance"] == pytest.approx(5.0)
    # the 0.45 limit (4,277 lx) is 700 lx from every hour but the 5,000 lx ones: no error
    assert g.columns_se["DGP>0.45"][0] == 0 and not g.classes["minimum"]["marginal"]
    assert g.columns_se["DGPs_max"][0] == pytest.approx(DGPS_SLOPE * 100)


def _study(tmp_path):
    scene = tmp_path / "room.rad"
    scene.write_text(room())
    pts = tmp_path / "grid.pts"
    pts.write_text("2 1 0.8 0 0 1\n2 3 0.8 0 0 1\n")
    views = tmp_path / "views.pts"
    views.write_text("\n".join(" ".join(f"{v:g}" for v in row) for row in VIEWS) + "\n")
    return scene, pts, views, write(tmp_path, "site.epw", epw_lines())


def test_command_end_to_end(tmp_path, capsys):
    """daylum annual --views writes the views' files beside the sensors' (which are those of a
    run without views: the same seed, the same paths), and daylum report judges them."""
    scene, pts, views, epw = _study(tmp_path)
    quick = ["--samples", "16", "--target-error", "0", "-w", "1"]
    out, plain = tmp_path / "res", tmp_path / "plain"
    assert main(["annual", str(scene), "-p", str(pts), "--views", str(views), "--weather",
                 str(epw), "-o", str(out), *quick]) == 0
    assert "2 views, glare class" in capsys.readouterr().err
    assert main(["annual", str(scene), "-p", str(pts), "--weather", str(epw), "-o", str(plain),
                 *quick, "-q"]) == 0
    for name in ("illuminance.npy", "direct_sun.npy", "illuminance_stderr.npy"):
        assert np.array_equal(np.load(out / name), np.load(plain / name)), name
    ev = np.load(out / "view_illuminance.npy")
    se = np.load(out / "view_illuminance_stderr.npy")
    d = np.load(out / "dgp.npy")
    assert ev.shape == d.shape == se.shape == (8760, 2)
    assert d == pytest.approx(np.minimum(6.22e-5 * ev + 0.184, 1), abs=1e-6)
    assert np.load(out / "dgp_stderr.npy") == pytest.approx(
        np.where(d < 1, 6.22e-5 * se, 0), abs=1e-7)
    csv = np.loadtxt(out / "dgp.csv", delimiter=",", skiprows=1)
    assert csv[:, 3:] == pytest.approx(d, abs=1e-5)
    meta = json.loads((out / "metrics.json").read_text())
    for f in ("views.tsv", "dgp.npy", "view_illuminance.npy"):
        assert f in meta["files"]
    glare = meta["glare"]
    assert glare["views"] == 2 and glare["occupied_hours"] == 3650
    occ = np.loadtxt(out / "hours.csv", delimiter=",", skiprows=1, usecols=5).astype(bool)
    for name, t, _ in EN17037_GLARE:
        share = 100 * np.count_nonzero(d[occ] > t, axis=0) / occ.sum()
        assert meta["grid"][f"glare_{name}_exceedance"] == pytest.approx(share.max())
        assert glare["classes"][name]["worst_exceedance"] == pytest.approx(share.max())
        assert f"glare_{name}_exceedance" in meta["grid_stderr"]
    tsv = np.loadtxt(out / "views.tsv", comments="#", skiprows=5)
    assert tsv[:, :6] == pytest.approx(VIEWS)
    # views.tsv: the columns of daylum.annual.glare in order
    head = [ln for ln in (out / "views.tsv").read_text().splitlines()
            if not ln.startswith("#")][0].split("\t")
    assert tsv[:, head.index("DGP>0.35")] == pytest.approx(
        100 * np.count_nonzero(d[occ] > 0.35, axis=0) / occ.sum(), abs=1e-4)
    assert meta["settings"]["views"] == str(views)
    from daylum.annual.output import read_results

    back = read_results(out)
    assert np.array_equal(back.dgp, d) and back.views["glare_level"] == pytest.approx(
        tsv[:, head.index("glare_level")])
    assert read_results(plain).views is None

    rc = main(["report", str(out), "--criteria", "en17037-annual", "-o",
               str(tmp_path / "r.html"), "--no-pictures"])
    assert rc == 0
    err = capsys.readouterr().err
    assert f"glare class: {glare['level']}" in err
    rep = json.loads((tmp_path / "r.json").read_text())["grids"][0]
    verdicts = {v["target"]: v for v in rep["verdicts"]}
    for name, _, _ in EN17037_GLARE:
        v = verdicts[f"glare-{name}"]
        value = v["rules"][0]["value"]
        assert value == pytest.approx(glare["classes"][name]["worst_exceedance"])
        assert v["verdict"] in ("pass", "fail", "marginal")
        if v["verdict"] != "marginal":
            assert (v["verdict"] == "pass") == (value <= 5)
    assert any("simplified DGP" in n for n in rep["notes"])


def test_bad_views_file(tmp_path, capsys):
    scene, pts, views, epw = _study(tmp_path)
    views.write_text("2 2 1.2 0 -1 0\n2 2 oops 0 1 0\n")
    out = tmp_path / "res"
    rc = main(["annual", str(scene), "-p", str(pts), "--views", str(views), "--weather",
               str(epw), "-o", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and f"{views}:2:" in err and "Traceback" not in err and not out.exists()
    views.write_text("# nothing\n")
    rc = main(["annual", str(scene), "-p", str(pts), "--views", str(views), "--weather",
               str(epw), "-o", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and f"{views}: no sensor points" in err and not out.exists()


def test_annual_takes_the_shared_tracing_options(capsys):
    """-ab, -n and Radiance's unused options as in daylum grid; the irradiance cache is not an
    option of the annual study (its coefficients take full paths)."""
    import argparse

    from daylum.commands import annual

    p = argparse.ArgumentParser(prog="daylum annual")
    annual.add_arguments(p)
    opts = {s for a in p._actions for s in a.option_strings}
    assert {"-ab", "-n", "-w", "-s", "--time-limit", "--allow-exec", "--views"} <= opts
    assert not opts & {"--cache", "-aa", "--direct-only"}
    with pytest.raises(SystemExit) as e:
        p.parse_args(["x.rad", "-p", "p.pts", "--weather", "w.epw", "-o", "r", "-ad", "512"])
    assert e.value.code == 2
    assert "-ad is a Radiance option daylum does not use" in capsys.readouterr().err


@pytest.mark.radiance
def test_one_hour_against_rtrace(radiance, tmp_path):
    """A view facing the window and one facing the side wall, a sunny spring morning:
    daylum's DGPs of the hour against rtrace -I's vertical illuminance under real gendaylit's
    sky through the same formula, within 4 standard errors + 6 % of Ev (rtrace's own error at
    these settings: -ab 5 truncation, ambient cache and sampling; -ad 1024 moves it by 5 %)."""
    import daylum.scene
    from daylum.annual.trace import annual_trace, prepare

    rows = [(3, 21, 9.5, 500, 90)]
    w = weather(rows)
    scene, _ = prepare(daylum.scene.load_text(room(), "room.rad"))
    res = annual_trace(scene, VIEWS, w, samples=1024, target_error=0, workers=1)
    (tmp_path / "room.rad").write_text(room())
    glows = ("skyfunc glow sky_glow 0 0 4 1 1 1 0\nsky_glow source sky 0 0 4 0 0 1 180\n"
             "skyfunc glow ground_glow 0 0 4 1 1 1 0\n"
             "ground_glow source ground 0 0 4 0 0 -1 180\n")
    pts = "\n".join(" ".join(f"{v:g}" for v in r) for r in VIEWS) + "\n"
    for h, (mo, day, hour, dni, dhi) in enumerate(rows):
        sky = radiance("gendaylit", str(mo), str(day), str(hour), "-W", str(dni), str(dhi),
                       "-a", "37.42", "-o", "5.9", "-m", "-15", "-g", "0.2")
        (tmp_path / "sky.rad").write_text(sky + glows)
        oct_ = radiance("oconv", "sky.rad", "room.rad", cwd=tmp_path, text=False)
        (tmp_path / "s.oct").write_bytes(oct_)
        out = radiance("rtrace", "-h", "-I", "-ab", "5", "-ad", "512", "-as", "128", "-aa",
                       "0.2", "-ar", "16", "-lw", "1e-4", "s.oct", input=pts, cwd=tmp_path,
                       timeout=120)
        rgb = np.array([[float(x) for x in ln.split()] for ln in out.splitlines() if ln.strip()])
        ev_ref = 179 * rgb @ np.array([0.265, 0.670, 0.065])
        ev, se = res.illuminance[h], res.stderr[h]
        assert np.all(ev_ref > 50)
        tol = DGPS_SLOPE * (4 * se + 0.06 * ev_ref)
        assert np.all(np.abs(dgps(ev) - dgps(ev_ref)) <= tol), (h, ev, ev_ref, se)


def test_views_do_not_draw_the_blinds():
    """LM-83's blinds rule counts the sensors only: a view in full sun (traced as the last
    sensor, rule_sensors leaving it out) draws no blind over a grid in the shade; counted as
    a sensor it would."""
    import daylum.scene
    from daylum.annual.trace import annual_trace, prepare
    from tests.annual.test_coefficients import BLIND, _in_sun

    w = weather([(12, 21, 12.5, 700, 60), (12, 21, 12.5, 0, 150)])
    p, _ = _in_sun(w, 0)
    shaded_grid = np.array([[2, 3.5, 0.8, 0, 0, 1], [1, 3.5, 0.8, 0, 0, 1]])
    view = np.array([[*p, 0, 0, 1]])  # the sun's disc on the eye
    open_, _ = prepare(daylum.scene.load_text(room(), "room.rad"))
    shut, _ = prepare(daylum.scene.load_text(room() + BLIND, "room.rad"))
    kw = dict(samples=16, target_error=0, workers=1, shade=shut)
    res = annual_trace(open_, np.vstack([shaded_grid, view]), w, rule_sensors=2, **kw)
    assert res.direct_sun[0, 2] > 1000 and not res.shaded.any()
    both = annual_trace(open_, np.vstack([shaded_grid, view]), w, **kw)
    assert both.shaded.tolist() == [True, False]  # counted as a sensor it would draw them
