"""The irradiance cache of dense grids (daylum.drivers.cache, daylum.trace.cache) against closed
forms and full paths,
and the projected-solid-angle portal sampling it relies on (daylum.lights.distant.Portals)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import daylum.drivers
import daylum.scene
from daylum.drivers import cache

ROOT = Path(__file__).resolve().parents[2]
VAL = ROOT / "scenes" / "validation"


def _case(name):
    d = VAL / name
    pts = np.loadtxt(d / "grid.pts", ndmin=2)
    exp = np.genfromtxt(d / "expected.tsv", delimiter="\t", names=True, dtype=None,
                        encoding="utf-8")
    return daylum.scene.load(d / "scene.rad"), pts, np.asarray(exp["expected_lux"], float)


@pytest.mark.parametrize("name", ["17_radiosity_room", "10_furnace_rho08"])
def test_cache_meets_closed_forms(name):
    """Cache on: the radiosity room (independent patch radiosity) and the 0.8 furnace
    (E = pi L (r/R)^2 / (1 - rho (1 - (r/R)^2)) plus the direct term) within 2 % + 3 sigma."""
    scene, pts, exp = _case(name)
    res = daylum.drivers.irradiance(scene, pts, cache="on", samples=256, workers=1)
    assert res.settings["cache_records"] > 0
    dev = np.abs(res.lux - exp)
    assert np.all(dev <= 0.02 * exp + 3 * res.lux_stderr), (res.lux, exp, res.lux_stderr)


def test_cache_agrees_with_full_paths_on_office():
    """Daylit office (sky through a glazed window): cache on and off agree within 3 % + 3
    combined sigma at every sensor, and the cache's records really served the sensors."""
    scene = daylum.scene.load(ROOT / "scenes" / "office" / "office.rad")
    pts = np.loadtxt(ROOT / "sensors" / "office.pts")[::6]
    on = daylum.drivers.irradiance(scene, pts, cache="on", samples=256, target_error=0,
                                 workers=1)
    off = daylum.drivers.irradiance(scene, pts, cache="off", samples=2048, target_error=0,
                                  workers=1)
    sig = np.hypot(on.lux_stderr, off.lux_stderr)
    assert np.all(np.abs(on.lux - off.lux) <= 0.03 * off.lux + 3 * sig), (on.lux, off.lux)
    assert on.settings["cache_records"] > 20


def test_cache_same_numbers_for_any_worker_count():
    scene, pts, _ = _case("17_radiosity_room")
    a = daylum.drivers.irradiance(scene, pts, cache="on", samples=64, target_error=0, workers=1)
    b = daylum.drivers.irradiance(scene, pts, cache="on", samples=64, target_error=0, workers=2)
    assert np.array_equal(a.lux, b.lux)
    assert np.array_equal(a.lux_stderr, b.lux_stderr)


def test_record_noise_term_matches_the_spread_between_record_sets(monkeypatch):
    """The records' share of a sensor's reported variance (sum over records of the sensor's
    weight squared times the record's variance) predicts how much the sensor's value moves
    when only the records are traced again with other random numbers (same record points,
    same gather paths): pooled over sensors, empirical / predicted variance within 0.3-2.
    The prediction is conservative by about 2x (measured 0.55 over 16 record sets): a record's
    variance comes from the spread of its batches, and its paths follow one low-discrepancy
    sequence, whose whole is better than two independent halves."""
    from daylum.drivers.passes import SensorPaths, passes
    from daylum.drivers.runner import LocalRunner
    from daylum.trace.settings import make_settings

    scene, pts, _ = _case("17_radiosity_room")
    monkeypatch.setattr(cache, "RECORD_SAMPLES", 8)
    monkeypatch.setattr(cache, "RECORD_MAX", 8)
    st = make_settings(samples=64, target_error=0, workers=1, cache="on")
    runner = LocalRunner(scene, st)
    vals, pred = [], []
    for k in range(6):
        monkeypatch.setattr(cache, "SEED_RECORD", 0x5EED_0003 + 7919 * k)
        c = cache.build(runner, pts, st)
        acc = passes(runner, pts, SensorPaths(st, c))
        vals.append(acc.lux)
        pred.append(acc.var_cache_lux)
    emp = np.var(np.array(vals), axis=0, ddof=1)
    ratio = emp.sum() / np.mean(pred, axis=0).sum()
    assert 0.3 < ratio < 2.0, ratio


def test_auto_cache_only_for_dense_grids():
    from daylum.drivers.cache import use_cache
    from daylum.trace.settings import make_settings

    st = make_settings()
    assert not use_cache(st, cache.AUTO_SENSORS - 1)
    assert use_cache(st, cache.AUTO_SENSORS)
    assert not use_cache(make_settings(direct_only=True), 10**6)
    assert not use_cache(make_settings(cache="off"), 10**6)


def _window():
    a, b, c, d = (np.array(v, float) for v in
                  ([0.5, 0, 0.9], [3.5, 0, 0.9], [3.5, 0, 2.4], [0.5, 0, 2.4]))
    return np.array([[a, b, c], [a, c, d]]), np.array([a, b, c, d])


def _lambert(x, n, poly):
    """Closed form: projected solid angle of a polygon from x with normal n (Lambert):
    1/2 sum_i angle(v_i, v_i+1) n . unit(v_i x v_i+1), for a polygon above the horizon."""
    v = poly - x
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    tot = 0.0
    for i in range(len(v)):
        a, b = v[i], v[(i + 1) % len(v)]
        g = np.cross(a, b)
        tot += np.arccos(np.clip(a @ b, -1, 1)) * (n @ g) / np.linalg.norm(g)
    return 0.5 * abs(tot)


@pytest.mark.parametrize("x", [[1.0, 3.0, 0.8], [1.62, 0.08, 0.8], [3.9, 0.1, 0.8]])
def test_projected_portal_sampling_is_exact_and_lower_noise(x):
    """E[1/pdf] is the window's solid angle and E[cos/pdf] its projected solid angle
    (Lambert's closed form) under the mixed sampling; far from the window the relative
    spread of cos/pdf is at least 2x below uniform solid-angle sampling."""
    from daylum.lights.distant import Portals
    from daylum.lights.spherical import solid_angle

    tris, poly = _window()
    P = Portals(tris)
    m = 60000
    rng = np.random.default_rng(3)
    X = np.tile(x, (m, 1))
    n = np.tile([0.0, 0.0, 1.0], (m, 1))
    D = P.sample_mixed(X, n, rng.random(m), rng.random(m), rng.random(m))
    pdf = P.pdf_mixed(X, n, D)
    assert np.all(pdf > 0)
    om = sum(solid_angle(X[:1], t)[0] for t in tris)
    assert np.mean(1 / pdf) == pytest.approx(om, rel=0.02)
    w = np.maximum(D[:, 2], 0) / pdf
    assert w.mean() == pytest.approx(_lambert(np.asarray(x), np.array([0, 0, 1.0]), poly),
                                     rel=0.02)
    if x[1] > 1:
        Du = P.sample(X, rng.random(m), rng.random(m))
        wu = np.maximum(Du[:, 2], 0) / P.pdf(X, Du)
        assert w.std() / w.mean() < 0.5 * wu.std() / wu.mean()


def test_progress_covers_records_and_sensors():
    """One progress bar over the records' passes and the sensors' passes: never backwards,
    never beyond its total, ending at it."""
    scene, pts, _ = _case("17_radiosity_room")
    seen = []
    res = daylum.drivers.irradiance(scene, pts, cache="on", samples=64, target_error=0,
                                  workers=1, progress=lambda d, t: seen.append((d, t)))
    assert res.settings["cache_records"] > 0 and len(seen) >= 2
    done = [d for d, _ in seen]
    assert done == sorted(done) and all(d <= t for d, t in seen)
    assert seen[-1][0] == seen[-1][1]


def test_cli_cache_option_and_summary(tmp_path, capsys):
    """`daylum grid --cache on` names the cache in its summary line and the TSV settings;
    --cache off traces full paths and says so."""
    from daylum.cli import main

    d = VAL / "17_radiosity_room"
    out = tmp_path / "g.tsv"
    assert main(["grid", str(d / "scene.rad"), "--points", str(d / "grid.pts"), "--cache",
                 "on", "--samples", "64", "--target-error", "0", "--format", "tsv", "-o",
                 str(out)]) == 0
    err = capsys.readouterr().err
    assert "irradiance cache of" in err
    assert "--cache on --cache-accuracy 0.2" in out.read_text()
    assert main(["grid", str(d / "scene.rad"), "--points", str(d / "grid.pts"), "--cache",
                 "off", "--samples", "64", "--target-error", "0", "--format", "tsv", "-o",
                 str(out)]) == 0
    assert "irradiance cache" not in capsys.readouterr().err
    assert "--cache off" in out.read_text()
    assert main(["grid", str(d / "scene.rad"), "--points", str(d / "grid.pts"),
                 "--cache-accuracy", "2"]) == 2
    assert "--cache-accuracy" in capsys.readouterr().err
